// Opens libvalo_oiio.so (scene/oiio_module.hpp) once, on the first image that needs it.

#include <dlfcn.h>

#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "scene/oiio_module.hpp"

namespace valo::scene::oiio {
namespace {

// The module by name first: the dynamic loader searches the program's run path, which points at
// the installed module (the valo program's, and any program linking the installed valo::scene:
// cmake/Install.cmake). Then where this build tree made it, for valo's own programs and tests and
// for projects that add valo with add_subdirectory.
const Functions* load() {
  std::string why;
  for (const char* candidate : {VALO_OIIO_MODULE_NAME, VALO_OIIO_MODULE_BUILD_PATH}) {
    // RTLD_LOCAL: OpenImageIO's symbols stay out of the program's scope. Never closed: OpenImageIO
    // keeps threads and static state for the life of the process.
    void* module = ::dlopen(candidate, RTLD_NOW | RTLD_LOCAL);
    if (!module) {
      why += fmt::format("{}{}", why.empty() ? "" : "; ", ::dlerror());
      continue;
    }
    using Entry = const Functions* (*)(int);
    const auto entry = reinterpret_cast<Entry>(::dlsym(module, "valo_oiio_functions"));
    if (const Functions* functions = entry ? entry(kVersion) : nullptr) return functions;
    why += fmt::format("{}{}: not the module of this build (interface version {})", why.empty() ? "" : "; ", candidate,
                       kVersion);
  }
  throw std::runtime_error(fmt::format("cannot load valo's OpenImageIO module: {}", why));
}

}  // namespace

const Functions& functions() {
  static const Functions* const loaded = load();  // a throw leaves it for the next call to retry
  return *loaded;
}

}  // namespace valo::scene::oiio
