#pragma once
// The realtime backends by name (soft, gl) for the suite and the studies: one frame renderer,
// built once so that tessellation and uploads stay outside frame timings, and the ray-cast
// surface that measures a technique's implementation error.
#include <functional>
#include <string>
#include <vector>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/enum_names.hpp"

namespace valo::app {

enum class Backend { Soft, Gl };
inline constexpr scene::EnumNames<Backend, 2> kBackendNames{{{Backend::Soft, "soft"}, {Backend::Gl, "gl"}}};

// The backends this valo was built with: soft, and gl where libepoxy was found.
std::vector<std::string> builtBackends();

// Renders one frame; the image passed in is reused when the backend can (soft).
using FrameRenderer = std::function<realtime::RasterResult(scene::Image reuse)>;

// The one place a backend is chosen. Throws scene::InputError naming `backend` when it is not a
// backend's name or this valo was built without it, and GlUnavailable when GL cannot run here.
FrameRenderer makeRenderer(const scene::Scene& scene, const realtime::RasterOptions& options,
                           const std::string& backend);

// The reference's ray-cast of a shading technique (flat, gouraud; phong for the others).
reference::Surface techniqueSurface(realtime::Shading shading);

}  // namespace valo::app
