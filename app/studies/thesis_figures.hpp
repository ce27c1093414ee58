#pragma once
// `valo figures` (docs/figures.md): the thesis' sphere figures regenerated from data/ — the
// triangle sphere (fig. 1), unlit (3), flat without specular (7), Gouraud without specular (9),
// Gouraud with specular at several rotations (10), Phong (12) — each beside the exact reference
// with its error map, and the thesis' qualitative claims measured:
//   - flat shading shows the mesh: luminance steps across triangle edges, error at the edges;
//   - Gouraud suffices for matte surfaces, not for highlights;
//   - Gouraud's highlight changes shape as the sphere turns, Phong's does not;
//   - Blinn-Phong needs a different exponent than Phong for the same highlight (n_B ≈ 4 n_P).
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/studies/timing_verdict.hpp"
#include "scene/data_path.hpp"

namespace valo::studies {

// One figure: the technique's image and its strip beside the exact reference (PNG files in the
// output folder), with its error against the reference.
struct Figure {
  int number = 0;  // the thesis' figure number
  std::string title, image, strip;
  double interiorRmse = 0, interiorMax = 0, flipMean = 0;
  std::size_t silhouettePixels = 0;
};

// One of the thesis' claims, with the criterion it is judged by and the numbers measured (a JSON
// object of the claim's own shape, for readers only). `holds`: the criterion on errors, which sets
// the exit code. A cost claim also has a verdict from timings (timing_verdict.hpp), which is
// reported and never fails the run: machines differ, and a busy one cannot tell.
struct Claim {
  std::string claim, criterion;
  bool holds = false;
  std::optional<Verdict> verdict;  // a cost claim's; otherwise that of `holds`
  nlohmann::json numbers;

  Verdict verdictOf() const { return verdict.value_or(holds ? Verdict::Supports : Verdict::Contradicts); }
};

// What one of the thesis' literal definitions (scene/variants.hpp) costs one technique: its
// interior RMSE against the exact surface with valo's definition and with the thesis'.
struct DefinitionCost {
  std::string variant, value, technique;
  double valoRmse = 0, thesisRmse = 0;
};

struct ThesisFigures {
  std::vector<Figure> figures;
  std::vector<Claim> claims;
  std::vector<DefinitionCost> definitions;

  bool allHold() const;
};

// figures.json (schema "valo.figures/1").
nlohmann::json toJson(const ThesisFigures& result);

// Writes the figures (PNG), figures.json and figures.md into `output`.
ThesisFigures thesisFigures(const std::filesystem::path& dataDir, const scene::DataPath& dataPath,
                            const std::filesystem::path& output);

}  // namespace valo::studies
