#pragma once
// How far a tessellated object's outline lies from the exact one: the Hausdorff distance between
// the pixels two images cover (their coverage masks), in pixels. For a circle of radius R drawn
// as its inscribed regular n-gon it is the sagitta R (1 - cos(pi / n)): the polygonal outline the
// thesis says Phong shading still shows, however smooth the interior.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace valo::studies {

struct OutlineDeviation {
  std::size_t differing = 0;  // pixels covered in one mask only
  double hausdorffPx = 0;     // max over them of the distance to the other mask's nearest pixel
};

// `a`, `b`: row-major masks (non-zero: covered), `width` wide. Distances between pixel centres;
// one farther than `searchPx` counts as `searchPx`.
OutlineDeviation outlineDeviation(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int width,
                                  int searchPx = 64);

}  // namespace valo::studies
