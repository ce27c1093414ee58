#include "realtime/gl/gl_context.hpp"

#include <cstdlib>
#include <string_view>
#include <vector>

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

namespace valo::realtime::gl {
namespace {

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      return fmt::format("EGL error 0x{:x}", e);
  }
}

bool hasExtension(const char* list, std::string_view name) {
  if (!list) return false;
  std::string_view s(list);
  for (std::size_t at = s.find(name); at != std::string_view::npos; at = s.find(name, at + 1))
    if ((at == 0 || s[at - 1] == ' ') && (at + name.size() == s.size() || s[at + name.size()] == ' ')) return true;
  return false;
}

EGLDisplay surfacelessDisplay(std::string& why) {
  if (!hasExtension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_MESA_platform_surfaceless")) {
    why = "EGL_MESA_platform_surfaceless is not available";
    return EGL_NO_DISPLAY;
  }
  EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) why = "surfaceless platform: " + eglErrorName(eglGetError());
  return d;
}

EGLDisplay deviceDisplay(std::string& why) {
  if (!hasExtension(eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS), "EGL_EXT_platform_device")) {
    why = "EGL_EXT_platform_device is not available";
    return EGL_NO_DISPLAY;
  }
  EGLDeviceEXT devices[16];
  EGLint count = 0;
  if (!eglQueryDevicesEXT(16, devices, &count) || count == 0) {
    why = "no EGL devices";
    return EGL_NO_DISPLAY;
  }
  for (EGLint i = 0; i < count; ++i) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    EGLint major, minor;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) return d;
  }
  why = "no EGL device could be initialized";
  return EGL_NO_DISPLAY;
}

}  // namespace

GlContext::GlContext() {
  const char* env = std::getenv("VALO_EGL_PLATFORM");
  const std::string platform = env ? env : "";
  if (!platform.empty() && platform != "surfaceless" && platform != "device")
    throw GlUnavailable(fmt::format(
        "no EGL display: VALO_EGL_PLATFORM=\"{}\" is not a platform valo knows (surfaceless, device)", platform));

  std::string why;
  EGLDisplay display = EGL_NO_DISPLAY;
  if (platform != "device") display = surfacelessDisplay(why);
  EGLint major = 0, minor = 0;
  if (display != EGL_NO_DISPLAY && !eglInitialize(display, &major, &minor)) {
    why = "surfaceless platform: eglInitialize: " + eglErrorName(eglGetError());
    display = EGL_NO_DISPLAY;
  }
  if (display == EGL_NO_DISPLAY && platform != "surfaceless") {
    std::string deviceWhy;
    display = deviceDisplay(deviceWhy);
    why = why.empty() ? deviceWhy : why + "; " + deviceWhy;
  }
  if (display == EGL_NO_DISPLAY) throw GlUnavailable("no EGL display: " + why);
  display_ = display;

  if (!eglBindAPI(EGL_OPENGL_API))
    throw GlUnavailable("no OpenGL through EGL: eglBindAPI: " + eglErrorName(eglGetError()));
  // A context without a config or surface (EGL_KHR_no_config_context, EGL_KHR_surfaceless_context).
  for (const auto& [maj, min] : {std::pair{4, 5}, std::pair{3, 3}}) {
    const EGLint attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           maj,     EGL_CONTEXT_MINOR_VERSION, min, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    EGLContext c = eglCreateContext(display, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (c != EGL_NO_CONTEXT) {
      context_ = c;
      version_ = maj * 10 + min;
      break;
    }
  }
  if (!context_) throw GlUnavailable("no OpenGL 4.5 or 3.3 core context: " + eglErrorName(eglGetError()));
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, static_cast<EGLContext>(context_)))
    throw GlUnavailable("cannot make the OpenGL context current: " + eglErrorName(eglGetError()));
  description_ = fmt::format("{} / {}", reinterpret_cast<const char*>(glGetString(GL_VERSION)),
                             reinterpret_cast<const char*>(glGetString(GL_RENDERER)));
  // Reversed depth (realtime/reversed_depth.hpp) needs glClipControl: core in 4.5.
  if (version_ < 45 && !epoxy_has_gl_extension("GL_ARB_clip_control"))
    throw GlUnavailable("the OpenGL context (" + description_ + ") has no glClipControl (GL 4.5 or ARB_clip_control)");
}

GlContext::~GlContext() {
  auto display = static_cast<EGLDisplay>(display_);
  if (display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_) eglDestroyContext(display, static_cast<EGLContext>(context_));
  eglTerminate(display);
}

}  // namespace valo::realtime::gl
