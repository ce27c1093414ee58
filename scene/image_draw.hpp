#pragma once
// Drawing into display images (values already sRGB-encoded, as written by writePng with
// PngValues::Display): named colormaps and text. OpenImageIO does both (ImageBufAlgo::color_map,
// ImageBufAlgo::render_text through FreeType), through valo's module of it (scene/oiio_module.hpp).

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "scene/image.hpp"

namespace valo::scene {

using Rgb = std::array<float, 3>;

// The OpenImageIO colormaps valo offers: the perceptually uniform ones and turbo.
inline const std::vector<std::string> kColormapNames = {"magma", "viridis", "inferno", "plasma", "turbo"};

// `samples` evenly spaced entries of a named colormap, from its value at 0 to its value at 1.
// Throws InputError for an unknown name.
std::vector<Rgb> colormap(std::string_view name, int samples);

enum class TextAlign { Left, Center, Right };

// Draws one line of text with DejaVu Sans (Debian's fonts-dejavu-core) at `size` pixels, its top
// at row y. Throws std::runtime_error when the font cannot be loaded.
void drawText(Image& image, int x, int y, std::string_view text, int size, Rgb colour,
              TextAlign align = TextAlign::Left);

}  // namespace valo::scene
