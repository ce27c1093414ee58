#include "app/realtime_backend.hpp"

#include <memory>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"

#ifdef VALO_HAS_GL
#include "realtime/gl/gl_rasterizer.hpp"
#endif
#ifdef VALO_HAS_VULKAN
#include "realtime/vulkan/vulkan_rasterizer.hpp"
#endif

namespace valo::app {

std::vector<std::string> builtBackends() {
  std::vector<std::string> built = {scene::nameOf(kBackendNames, Backend::Soft)};
#ifdef VALO_HAS_GL
  built.push_back(scene::nameOf(kBackendNames, Backend::Gl));
#endif
#ifdef VALO_HAS_VULKAN
  built.push_back(scene::nameOf(kBackendNames, Backend::Vulkan));
#endif
  return built;
}

FrameRenderer makeRenderer(const scene::Scene& scene, const realtime::RasterOptions& options,
                           const std::string& backend) {
  const std::optional<Backend> chosen = scene::valueOf(kBackendNames, backend);
  if (!chosen)
    throw scene::InputError(
        fmt::format("backend '{}': not one of {}", backend, fmt::join(scene::allNames(kBackendNames), ", ")));
  switch (*chosen) {
    case Backend::Gl: {
#ifdef VALO_HAS_GL
      auto gl = std::make_shared<realtime::gl::GlRasterizer>(scene, options);
      return [gl](scene::Image) { return gl->render(); };
#else
      throw scene::InputError(
          "backend gl: this valo was built without the OpenGL backend (install libepoxy-dev and rebuild)");
#endif
    }
    case Backend::Vulkan: {
#ifdef VALO_HAS_VULKAN
      auto vulkan = std::make_shared<realtime::vulkan::VulkanRasterizer>(scene, options);
      return [vulkan](scene::Image) { return vulkan->render(); };
#else
      throw scene::InputError(
          "backend vulkan: this valo was built without the Vulkan backend (install libvulkan-dev, glslang-dev "
          "and spirv-tools and rebuild)");
#endif
    }
    case Backend::Soft:
      break;
  }
  auto soft = std::make_shared<realtime::Rasterizer>(scene, options);
  return [soft](scene::Image reuse) { return soft->render(std::move(reuse)); };
}

reference::Surface techniqueSurface(realtime::Shading shading) {
  return shading == realtime::Shading::Flat      ? reference::Surface::Flat
         : shading == realtime::Shading::Gouraud ? reference::Surface::Gouraud
         : shading == realtime::Shading::Scene   ? reference::Surface::Scene
                                                 : reference::Surface::Phong;
}

}  // namespace valo::app
