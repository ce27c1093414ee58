#pragma once
// `valo stress` (docs/stress.md): every case of the catalogue (stress_catalogue.hpp) through the
// double reference, the software rasterizer, the GL backend and a float evaluation of the
// reference's samples, with NaN/Inf counts, max errors and the bounds they must keep.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/studies/stress_report.hpp"

namespace valo::studies {

struct StressOptions {
  std::vector<std::string> backends{"soft", "gl"};
  bool large = true;  // include the 10M-triangle case
  std::string only;   // run only the cases whose name or category is this ("" for all)
  std::function<void(const StressCaseReport& result)> onCase;  // called as each case finishes
};

// Runs the catalogue and writes stress.json and stress.md (and the mesh files the mesh cases
// load, under meshes/) into `output`. A case fails when it exceeds one of its bounds or cannot run.
StressReport runStress(const std::filesystem::path& output, const StressOptions& options);

}  // namespace valo::studies
