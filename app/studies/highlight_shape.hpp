#pragma once
// The shape of a highlight: the pixels whose specular luminance exceeds a threshold, as a region
// described by its image moments (Hu, "Visual pattern recognition by moment invariants", IRE
// Trans. Information Theory 1962): area, centroid, the orientation of its major axis and its
// eccentricity. `valo figures` compares each technique's highlight with the exact one's as the
// sphere turns: the thesis says Gouraud's changes shape, which its area alone can hide.
#include <cstddef>
#include <vector>

namespace valo::studies {

struct HighlightShape {
  std::size_t area = 0;       // pixels
  double x = 0, y = 0;        // centroid, pixel centres at i + 0.5 (y down)
  double orientationDeg = 0;  // the major axis, from +x towards +y, in (-90, 90]
  double eccentricity = 0;    // sqrt(1 - minor² / major²) of the moments' ellipse: 0 round, → 1 long
};

// The region of `values` (row-major, `width` wide) above `threshold`; area 0 where there is none.
HighlightShape highlightShape(const std::vector<double>& values, int width, double threshold);

}  // namespace valo::studies
