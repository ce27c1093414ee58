#pragma once
// Mach bands as valo figures measures them: the change of an image's slope across the edges
// between regions (a rendered mesh's triangles), against the change within one region. Along
// rows and columns, over four pixels a, b | c, d with a, b in one region and c, d in one: the
// change |(Y_d - Y_c) - (Y_b - Y_a)|, counted as across an edge where the two regions differ.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace valo::studies {

struct SlopeChange {
  double across = 0, within = 0;  // mean changes
  std::size_t acrossCount = 0, withinCount = 0;
};

// `values` and `region` row-major, `width` wide; a region below 0 (background) is left out.
SlopeChange slopeChange(const std::vector<double>& values, const std::vector<std::int64_t>& region, int width);

}  // namespace valo::studies
