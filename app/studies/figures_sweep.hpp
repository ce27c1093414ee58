#pragma once
// `valo figures --sweep N,N,...` (docs/figures.md, "Sweeps over tessellation"): every figure and
// claim at each tessellation (a folder each), and each claim's measure (claim.hpp, ClaimMeasure)
// against the triangle count: sweep.json (schema "valo.figures-sweep/1"), sweep.csv and
// sweep.html, a plot per claim with its criterion's bound.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/studies/thesis_figures.hpp"

namespace valo::studies {

struct FiguresSweep {
  std::vector<int> tessellations;
  std::vector<ThesisFigures> runs;  // one per tessellation, in its order
  std::string command;

  bool allHold() const;
};

nlohmann::json toJson(const FiguresSweep& sweep);

// Throws scene::InputError when the scene has no analytic shape: a mesh has one tessellation.
FiguresSweep figuresSweep(const std::filesystem::path& dataDir, const scene::DataPath& dataPath,
                          const std::filesystem::path& output, FiguresOptions options,
                          const std::vector<int>& tessellations);

}  // namespace valo::studies
