#pragma once
// OpenImageIO, loaded when an image first needs it. Debian's libOpenImageIO brings in about 260
// shared libraries (GDAL, OpenCV, DCMTK, ...); linked into valo they took 0.3 s of every
// command's start, also of those that never touch it (`valo compare` of two EXR files, which
// scene/exr_reader.cpp reads; `valo --version`). So the code that calls OpenImageIO is a module of
// its own (scene/oiio_module.cpp, libvalo_oiio.so), opened with dlopen by functions() below, and
// scene/image_io.cpp and scene/image_draw.cpp call it through this table.
//
// The interface is plain data and standard types only: the module links none of valo's code, and
// reports errors as strings, which the callers turn into valo's exceptions.

#include <string>
#include <utility>
#include <vector>

namespace valo::scene::oiio {

// Raised whenever Functions or ImageHeader change: a module of another version is refused.
inline constexpr int kVersion = 1;

// The part of an OpenImageIO ImageSpec valo writes and reads.
struct ImageHeader {
  int width = 0, height = 0, depth = 1;
  std::vector<std::string> channels;
  int alphaChannel = -1, zChannel = -1;
  bool uint8 = false;                                        // 8-bit unsigned values; else 32-bit float
  std::vector<std::pair<std::string, std::string>> strings;  // string attributes
  std::vector<std::pair<std::string, int>> ints;             // integer attributes (written only)
  std::string colorSpace;                                    // oiio:ColorSpace, "" if none (read only)
};

// An open OpenImageIO ImageInput.
struct Reader;

enum class Align { Left, Center, Right };

// Each function returns "" on success, else OpenImageIO's error message.
struct Functions {
  int version;
  // Writes `pixels` (header.channels interleaved, rows from the top) to `file` in `format`
  // ("openexr", "png").
  std::string (*write)(const char* file, const char* format, const ImageHeader& header, const void* pixels);
  // Opens `file` and fills `header`; null with `error` set when it cannot.
  Reader* (*open)(const char* file, ImageHeader& header, std::string& error);
  // The whole first subimage, every channel, as float.
  std::string (*read)(Reader* reader, float* pixels);
  void (*close)(Reader* reader);
  // `samples` RGB entries of OpenImageIO's colormap `name`, from its value at 0 to its value at 1.
  std::string (*colormap)(const char* name, int samples, float* rgb);
  // Draws `text` into float pixels of `channels` channels, in place, its top at row y; text wholly
  // outside the image draws nothing.
  std::string (*drawText)(float* pixels, int width, int height, int channels, int x, int y, const char* text, int size,
                          const char* font, const float* colour, Align align);
};

// The module's functions, loaded on the first call (thread-safe). Throws std::runtime_error,
// naming the module and the loader's reason, when it cannot be loaded.
const Functions& functions();

}  // namespace valo::scene::oiio

// The module's one exported symbol: its table, or null when `version` is not its kVersion.
extern "C" const valo::scene::oiio::Functions* valo_oiio_functions(int version);
