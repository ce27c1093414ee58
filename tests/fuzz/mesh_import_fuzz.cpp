// libFuzzer target: mesh files through Assimp and valo's validation, welding and normal
// generation (scene/mesh_import.hpp), as OBJ, or PLY when the input starts "ply".
#include <cstdint>

#include "scene/error.hpp"
#include "scene/mesh_import.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const valo::fuzz::InputFile file(data, size, valo::fuzz::startsWith(data, size, "ply") ? ".ply" : ".obj");
  for (auto normals : {valo::scene::NormalSource::Auto, valo::scene::NormalSource::Generate}) {
    try {
      valo::scene::importMesh(file.path(), {normals, 60});
    } catch (const valo::scene::InputError&) {
    }
  }
  return 0;
}
