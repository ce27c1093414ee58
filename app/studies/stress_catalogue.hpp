#pragma once
// The cases of `valo stress` (docs/stress.md): scenes built to sit at the edges of the lighting
// equations and of float arithmetic, each with the bounds its numbers must keep.
#include <filesystem>
#include <string>
#include <vector>

#include "realtime/raster_options.hpp"
#include "scene/scene.hpp"

namespace valo::studies {

// What a case must keep. Errors are |difference| relative to max(1, |reference|): absolute for
// LDR values, float's relative precision for HDR ones.
struct StressBounds {
  // Each realtime frame against the ray-cast of its technique (reference::measureAgreement):
  // interior max error, and pixels covered differently with no silhouette within snapping distance.
  double realtime = 2e-4;
  std::size_t unexplainedCoverage = 0;
  // The lighting equation evaluated in float, in render space, at the exact reference's samples,
  // against the double evaluation.
  double floatEvaluation = 1e-5;
  // Where a case puts an input below float's resolution at one pixel (a light on the surface),
  // that many pixels may exceed `realtime` (and samples `floatEvaluation`), each still within
  // `outlierMax`: the physically possible range of the value.
  std::size_t outliers = 0;
  double outlierMax = 0;
  // Where a row of centres lies closer to an edge than a driver snaps vertices (1/256 px), the GL
  // and Vulkan backends' values there are the surface's wherever the snapped edge puts them: that
  // many more of their pixels may exceed `realtime`, within `outlierMax`.
  std::size_t driverOutliers = 0;
  // DESIGN's equation gates both terms on N.L > 0, and Phong's specular does not vanish as N.L
  // goes to 0: where float cannot decide the sign of N.L (a light in the surface's plane), the
  // specular term switches on or off. Adds the exact reference's largest specular term to
  // `realtime` and `floatEvaluation`.
  bool specularGate = false;
  // Cases that move or scale the scene: the largest difference of the exact reference and of each
  // software frame from the same frame of the unmoved case.
  double invariance = 1e-5;
  // Peak resident memory during the case, MiB; 0: not bounded.
  double peakMiB = 0;
};

struct StressCase {
  std::string category;  // grazing, shininess, half-vector, far-from-origin, directions, point-light, hdr, mesh, depth,
                         // visibility
  std::string name;      // unique, file-safe
  std::string description;
  scene::Scene scene;
  std::vector<realtime::Shading> techniques{realtime::Shading::Flat, realtime::Shading::Gouraud,
                                            realtime::Shading::Phong};
  int segments = 0;         // > 0: the --tessellation override for every technique
  std::string invariantTo;  // the case this one must render as (moved or scaled copies)
  // > 0 (the visibility cases): the exact reference must see the objects its ray-cast of this
  // tessellation sees, and every realtime frame those of its technique's ray-cast, at every pixel
  // off an object's boundary.
  int visibilitySegments = 0;
  StressBounds bounds;
};

// The catalogue. The mesh-file cases write their OBJ files into `meshDir` and load them through
// the scene loader, so the importer's validation is part of what is stressed. `large` adds the
// 10M-triangle case.
std::vector<StressCase> stressCatalogue(const std::filesystem::path& meshDir, bool large = true);

}  // namespace valo::studies
