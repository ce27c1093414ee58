// libFuzzer target: images through OpenImageIO and valo's loading and pairing (compare/
// image_pair.hpp), named by their magic bytes (EXR, PNG, Radiance HDR, TIFF, else PPM).
#include <cstdint>

#include "compare/image_pair.hpp"
#include "scene/error.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using valo::fuzz::startsWith;
  const char* extension = startsWith(data, size, "v/1\x01")                                  ? ".exr"
                          : startsWith(data, size, "\x89PNG")                                ? ".png"
                          : startsWith(data, size, "#?")                                     ? ".hdr"
                          : startsWith(data, size, "II*") || startsWith(data, size, "MM\0*") ? ".tif"
                                                                                             : ".ppm";
  const valo::fuzz::InputFile file(data, size, extension);
  try {
    const valo::compare::ComparedImage image = valo::compare::loadComparedImage(file.path(), 1 << 16);
    const valo::compare::ImagePair pair(image, image);
    (void)pair.finite();
  } catch (const valo::scene::InputError&) {
  }
  return 0;
}
