#include "app/realtime_backend.hpp"

#include <memory>
#include <stdexcept>

#ifdef VALO_HAS_GL
#include "realtime/gl/gl_rasterizer.hpp"
#endif

namespace valo::app {

FrameRenderer makeRenderer(const scene::Scene& scene, const realtime::RasterOptions& options, const std::string& backend) {
#ifdef VALO_HAS_GL
  if (backend == "gl") {
    auto gl = std::make_shared<realtime::gl::GlRasterizer>(scene, options);
    return [gl](scene::Image) { return gl->render(); };
  }
#endif
  if (backend != "soft") throw std::runtime_error("this valo was built without the OpenGL backend");
  auto soft = std::make_shared<realtime::Rasterizer>(scene, options);
  return [soft](scene::Image reuse) { return soft->render(std::move(reuse)); };
}

reference::Surface techniqueSurface(realtime::Shading shading) {
  return shading == realtime::Shading::Flat      ? reference::Surface::Flat
         : shading == realtime::Shading::Gouraud ? reference::Surface::Gouraud
                                                 : reference::Surface::Phong;
}

}  // namespace valo::app
