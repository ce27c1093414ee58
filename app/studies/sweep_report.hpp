#pragma once
// What `valo bench` measured (docs/bench.md): the sweep's points and, per lighting model, its
// analysis; written as bench.json (schema "valo.bench/1") and bench.csv. A non-finite error is
// written as "nan" or "inf".
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace valo::studies {

// Median milliseconds of each stage over a point's timed frames (realtime::RasterStats).
struct StageMs {
  double vertex = 0, setup = 0, raster = 0, shade = 0, frame = 0, gpu = 0;
};

struct SweepPoint {
  std::string id, technique, lighting, backend;
  int tessellation = 0;  // 0: the meshes as they are
  std::size_t triangles = 0, drawn = 0;
  int frames = 0;
  StageMs stages;
  double interiorRmse = 0, interiorMax = 0, flipMean = 0;
  std::size_t silhouettePixels = 0;
  bool pareto = false;  // on its lighting model's frontier of (frame time, interior RMSE)
};

struct SweepError {
  std::string id, error;
};

struct SweepReference {
  double ms = 0;
  int width = 0, height = 0;
};

// One technique at one error target: the triangles and frame time it needs, interpolated log-log
// between the sweep points either side of the target.
struct EqualError {
  std::optional<std::size_t> firstPoint;  // index of the first point at or below it; none: not reached
  double triangles = 0, frameMs = 0;
  std::optional<double> trianglesOverPhong;
  std::string reason;  // why it was not reached
};

struct TargetAnswer {
  double target = 0;                             // interior RMSE
  std::optional<std::size_t> cheapest;           // index of the fastest point at or below it
  std::map<std::string, EqualError> equalError;  // by technique
};

struct LightingAnalysis {
  std::vector<std::size_t> pareto;  // indices of the frontier's points, by frame time
  std::vector<TargetAnswer> targets;
};

struct SweepReport {
  std::string scene;
  int frames = 0;
  std::map<std::string, SweepReference> references;  // by lighting model
  std::vector<SweepPoint> points;
  std::vector<SweepError> errors;
  std::map<std::string, LightingAnalysis> analysis;  // by lighting model
};

nlohmann::json toJson(const SweepReport& report);
std::string csv(const SweepReport& report);

}  // namespace valo::studies
