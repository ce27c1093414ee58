#pragma once
// EXR files through OpenEXR's core library (openexr.h, OpenEXR 3): the only code that includes
// it. OpenImageIO reads EXR through OpenEXR's C++ library, which copies every value into the
// frame buffer a byte at a time; the core library's decoder, run here on every core one chunk at
// a time, reads a 1080p float ZIP file in about half the CPU time (docs/compare.md, "Reading").

#include <filesystem>
#include <optional>

#include "scene/image_io.hpp"

namespace valo::scene {

// Whether the file starts with the EXR magic number.
bool isExrFile(const std::filesystem::path& file);

// The file's first part as float, with the values OpenImageIO's reader gives (half widened
// exactly) and its channel order: within each layer, R, G, B, A first, then the others as
// stored. Metadata: the header's string attributes, under their EXR names.
// Returns nullopt for what is left to OpenImageIO: tiled, deep or multi-part files, and
// subsampled or integer channels. Throws InputError for a file it cannot read, and for one of
// more than `maxPixels` pixels (0: no limit) before reading its pixels.
std::optional<LoadedImage> readScanlineExr(const std::filesystem::path& file, std::size_t maxPixels);

}  // namespace valo::scene
