#pragma once
// The realtime backends by name (soft, gl) for the suite and the studies: one frame renderer,
// built once so that tessellation and uploads stay outside frame timings, and the ray-cast
// surface that measures a technique's implementation error.
#include <functional>
#include <string>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"

namespace valo::app {

// Renders one frame; the image passed in is reused when the backend can (soft).
using FrameRenderer = std::function<realtime::RasterResult(scene::Image reuse)>;

// Throws scene::InputError (GlUnavailable) when the GL backend cannot run here, and
// std::runtime_error for a backend this valo was built without.
FrameRenderer makeRenderer(const scene::Scene& scene, const realtime::RasterOptions& options, const std::string& backend);

// The reference's ray-cast of a shading technique (flat, gouraud; phong for the others).
reference::Surface techniqueSurface(realtime::Shading shading);

}  // namespace valo::app
