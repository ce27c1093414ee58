#pragma once
// Mach bands as valo figures measures them: the change of an image's slope across the edges
// between regions (a rendered mesh's triangles), against the change within one region. Along
// rows and columns, over four pixels a, b | c, d with a, b in one region and c, d in one: the
// change |(Y_d - Y_c) - (Y_b - Y_a)|, counted as across an edge where the two regions differ.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace valo::studies {

// `sharpness`: the change over the mean slope, |s_cd − s_ab| / ((|s_ab| + |s_cd|) / 2), the
// median over the edges where the slope is not 0. It is contrast-invariant: Wallis and Georgeson
// ("Mach bands and multiscale models of spatial vision", J. Vision 12(13):18, 2012) find that the
// probability of seeing a Mach band rises with this kind of ratio of second- to first-derivative
// response, and hardly with contrast.
struct SlopeChange {
  double across = 0, within = 0;  // mean changes
  std::size_t acrossCount = 0, withinCount = 0;
  double sharpness = 0;  // across edges
};

// `values` and `region` row-major, `width` wide; a region below 0 (background) is left out.
SlopeChange slopeChange(const std::vector<double>& values, const std::vector<std::int64_t>& region, int width);

}  // namespace valo::studies
