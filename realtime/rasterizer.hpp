#pragma once
// The software rasterizer: the scene drawn the way a GPU draws it (docs/design.md, "Shading
// techniques"), in the thesis' stages: application (tessellation), geometry (vertex transform,
// per-vertex lighting, clipping, viewport), rasterization (GL's coverage rules in fixed point,
// depth test LESS on 32-bit float depth, each object's cull mode) and per-pixel shading.

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "realtime/raster_options.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace valo::realtime {

struct RasterResult {
  scene::Image image;
  RasterStats stats;
  std::vector<std::uint32_t> writes;  // with countWrites: triangles covering each pixel centre, row-major
};

class Rasterizer {
 public:
  // Tessellates (the application stage) once; render() draws frames.
  Rasterizer(const scene::Scene& scene, const RasterOptions& options);
  ~Rasterizer();
  Rasterizer(const Rasterizer&) = delete;
  Rasterizer& operator=(const Rasterizer&) = delete;

  // One frame. Passing the previous frame's image reuses its memory when the size matches.
  // Safe to call from several threads: a frame keeps its per-frame storage (screen vertices,
  // set-up chunks) in the rasterizer to reuse it, so concurrent calls draw one after the other
  // (each frame already uses every core of its arena).
  RasterResult render(scene::Image reuse = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable std::mutex frame_;  // held by render(): the per-frame storage is shared
};

RasterResult rasterize(const scene::Scene& scene, const RasterOptions& options);

}  // namespace valo::realtime
