// libFuzzer target: scene files (scene/scene_file.hpp). Any input must load or throw InputError;
// a crash, a sanitizer report or another exception is a bug.
#include <cstdint>
#include <string>

#include "scene/error.hpp"
#include "scene/scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    // No data path: mesh paths resolve only beside the (non-existent) file or as absolute paths.
    valo::scene::parseScene(std::string(reinterpret_cast<const char*>(data), size), "/nonexistent/fuzz.json",
                            valo::scene::DataPath{});
  } catch (const valo::scene::InputError&) {
  }
  return 0;
}
