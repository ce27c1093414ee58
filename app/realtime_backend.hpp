#pragma once
// The realtime backends by name (soft, gl, vulkan) for the suite and the studies: one frame renderer,
// built once so that tessellation and uploads stay outside frame timings, and the ray-cast
// surface that measures a technique's implementation error.
#include <functional>
#include <string>
#include <vector>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/enum_names.hpp"

namespace valo::app {

enum class Backend { Soft, Gl, Vulkan };
inline constexpr scene::EnumNames<Backend, 3> kBackendNames{
    {{Backend::Soft, "soft"}, {Backend::Gl, "gl"}, {Backend::Vulkan, "vulkan"}}};

// The backends this valo was built with: soft, gl where libepoxy was found, vulkan where
// Vulkan-Hpp and shaderc were.
std::vector<std::string> builtBackends();

// The backends that compile GLSL, and so run a user's lighting function (`--shader-lighting`).
inline bool runsGlsl(const std::string& backend) { return backend == "gl" || backend == "vulkan"; }

// Renders one frame; the image passed in is reused when the backend can (soft).
using FrameRenderer = std::function<realtime::RasterResult(scene::Image reuse)>;

// The one place a backend is chosen. Throws scene::InputError naming `backend` when it is not a
// backend's name or this valo was built without it, and GlUnavailable or VulkanUnavailable (both
// InputErrors) when the backend cannot run here.
FrameRenderer makeRenderer(const scene::Scene& scene, const realtime::RasterOptions& options,
                           const std::string& backend);

// The reference's ray-cast of a shading technique (flat, gouraud, scene; phong for the others).
reference::Surface techniqueSurface(realtime::Shading shading);

}  // namespace valo::app
