#pragma once
// Error maps as display images (sRGB-encoded RGB, for writePng with PngValues::Display), each with
// a colour bar and its numeric scale drawn to the right (docs/compare.md, "Heatmaps").

#include <string>
#include <string_view>

#include "compare/image_pair.hpp"
#include "scene/image.hpp"

namespace valo::compare {

enum class HeatScale { Linear, Log };
inline constexpr scene::EnumNames<HeatScale, 2> kHeatScaleNames{
    {{HeatScale::Linear, "linear"}, {HeatScale::Log, "log"}}};

struct HeatmapOptions {
  std::string colormap = "magma";  // perceptually uniform: magma, viridis or inferno
  HeatScale scale = HeatScale::Linear;
  double max = 0;      // top of the scale; 0: the largest finite |Δ| of the pair
  double decades = 4;  // log scale: the bar spans [max · 10^−decades, max]
};

inline constexpr int kColourBarWidth = 110;  // pixels the colour bar adds to the right of a map

// Where the bar of a map w pixels wide and h high is drawn: columns [x0, x1), rows top (the
// scale's top, the colormap's end) to bottom (its start), inclusive.
struct ColourBar {
  int x0, x1, top, bottom;
};
ColourBar colourBarOf(int w, int h);

// |Δ| = max over R, G, B of |test − ref| (linear). Pixels holding NaN or Inf are pure green.
scene::Image heatmap(const ImagePair& pair, const HeatmapOptions& options);

// test − ref of luminance through a diverging map: blue where the test is darker, red where it
// is brighter, grey where they agree; symmetric scale ±max (0: the largest finite |ΔY|).
scene::Image signedMap(const ImagePair& pair, const HeatmapOptions& options);

// reference | test | map side by side under a row of labels.
scene::Image strip(const ImagePair& pair, const scene::Image& map, std::string_view mapLabel);

// The pixels of the maps (heatmap and signed map) and of the strip drawn for a w x h pair, so
// that --max-pixels bounds them before they are allocated (a strip is over three times the pair).
std::size_t mapPixels(int w, int h);
std::size_t stripPixels(int w, int h);

}  // namespace valo::compare
