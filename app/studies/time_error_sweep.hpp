#pragma once
// `valo bench SCENE -o OUTDIR` (docs/bench.md): time against error. Every point of tessellation ×
// technique × lighting model × backend is rendered `frames` times (the median frame time and the
// median of each stage kept) and compared with the exact reference of its lighting model
// (interior RMSE and max, FLIP mean, silhouette pixels). Per lighting model: the Pareto frontier
// of (frame time, interior RMSE), the cheapest point below each error target, and at equal error
// the triangles and time each technique needs. Written as bench.json, bench.csv and index.html.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/studies/sweep_report.hpp"
#include "realtime/raster_options.hpp"
#include "scene/scene.hpp"

namespace valo::studies {

struct SweepOptions {
  // Segments for the analytic shapes; a scene of meshes only has one point, the meshes as they are.
  std::vector<int> tessellations = {8, 16, 32, 64, 128, 256, 512, 1024};
  std::vector<realtime::Shading> techniques = {realtime::Shading::Flat, realtime::Shading::Gouraud,
                                               realtime::Shading::Phong};
  std::vector<scene::LightingModel> lighting = {scene::LightingModel::Phong, scene::LightingModel::BlinnPhong};
  std::vector<std::string> backends = {"soft"};                 // soft, gl
  int frames = 5;                                               // timed frames per point, after one warm-up frame
  int width = 0, height = 0;                                    // 0: the camera's
  std::vector<double> errorTargets = {3e-2, 1e-2, 3e-3, 1e-3};  // interior RMSE
  // Called after each point: points done, points in all, what was measured.
  std::function<void(std::size_t, std::size_t, const std::string&)> progress;
};

SweepReport timeErrorSweep(const scene::Scene& scene, const SweepOptions& options, const std::filesystem::path& output);

}  // namespace valo::studies
