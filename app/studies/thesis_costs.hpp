#pragma once
// The thesis' cost claims, measured on one backend (docs/figures.md, "The cost claims"): Blinn's
// half vector against Phong's reflection vector per pixel, per-vertex (Gouraud) against per-pixel
// (Phong) lighting as triangles and covered pixels grow, and whether each technique draws a
// frame within 33 ms (30 fps) at the thesis' scale and at 1080p. Each from alternated runs, as
// medians with bootstrap 95 % intervals and verdicts (timing_verdict.hpp).
#include <string>
#include <vector>

#include "app/studies/claim.hpp"
#include "scene/scene.hpp"

namespace valo::studies {

struct CostOptions {
  std::string backend = "soft";  // app::kBackendNames; GL and Vulkan are timed by their GPU timers
  int rounds = 15;               // frames per technique, alternated
};

// `shiny`: the specular sphere at the thesis' scale (its own size and tessellation).
std::vector<Claim> thesisCosts(const scene::Scene& shiny, const CostOptions& options);

}  // namespace valo::studies
