#pragma once
// One frame renderer of either realtime backend (soft, gl), built once so that tessellation and
// uploads stay outside frame timings. The one place the studies choose a backend by name.
#include <functional>
#include <memory>
#include <string>

#include "realtime/rasterizer.hpp"

namespace valo::app {

struct RealtimeBackend {
  std::shared_ptr<void> keep;  // the rasterizer the function draws with
  std::function<realtime::RasterResult(scene::Image reuse)> render;
};

// Throws scene::InputError (GlUnavailable) when the GL backend cannot run here, and
// std::runtime_error for a backend this valo was built without.
RealtimeBackend makeBackend(const scene::Scene& scene, const realtime::RasterOptions& options, const std::string& backend);

}  // namespace valo::app
