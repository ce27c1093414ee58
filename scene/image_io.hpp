#pragma once
// Image files through OpenImageIO (its module, scene/oiio_module.hpp, opened on first use), except
// that scanline EXR files are read through OpenEXR's core library (scene/exr_reader.hpp), which is
// faster. Every write is atomic.

#include <filesystem>

#include "scene/image.hpp"

namespace valo::scene {

// Lossless float EXR (ZIP compression): every channel under its name, metadata as string
// attributes. Reading it back gives the same bits.
void writeExr(const Image& image, const std::filesystem::path& file);

// Display PNG: R, G, B clamped to [0, 1], sRGB-encoded (IEC 61966-2-1), 8 bit. For looking at
// only; comparisons use the linear data. Display values (heatmaps, colour bars, text drawn by
// image_draw.hpp) are already encoded and are written as they are.
enum class PngValues { Linear, Display };
void writePng(const Image& image, const std::filesystem::path& file, PngValues values = PngValues::Linear);

// Any image OpenImageIO reads (EXR, PNG, HDR, TIFF, ...), as float, with the same values
// whichever library reads it. 8- and 16-bit files keep their
// encoded values in [0, 1]; `encoding` tells which transfer function the file declared.
struct LoadedImage {
  Image image;
  std::string encoding;  // OpenImageIO's oiio:ColorSpace ("Linear", "sRGB", ...), "" if none
};
// A file of more than `maxPixels` pixels (0: no limit) is an InputError, found before reading.
LoadedImage readImage(const std::filesystem::path& file, std::size_t maxPixels = 0);
// That check, for the readers: throws the InputError when width × height exceeds maxPixels.
void checkPixelCount(const std::filesystem::path& file, int width, int height, std::size_t maxPixels);

// The sRGB transfer function (IEC 61966-2-1) and its inverse, on [0, 1].
float srgbFromLinear(float linear);
float linearFromSrgb(float encoded);

}  // namespace valo::scene
