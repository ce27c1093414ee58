#pragma once
// Local error: the worst N×N window of |Δ|, so that a small concentrated defect is not averaged
// away by a large image (Skia Gold's `sample_area`, Unreal's local versus global error). The
// gate reads it as `local(N)` (gate.hpp).

#include <vector>

#include "compare/image_pair.hpp"

namespace valo::compare {

struct LocalError {
  int size = 0;        // N
  double mean = 0;     // the worst window's sum of |Δ| over its pixels of the mask, divided by N²
  int x = -1, y = -1;  // the top-left pixel of the first (row-major) worst window
};

struct LocalRequest {
  Mask mask = Mask::All;
  int channel = 0;  // a stat channel (error_stats.hpp); pooled: the mean of |Δ| over R, G, B
  int size = 0;

  friend bool operator==(const LocalRequest&, const LocalRequest&) = default;
};

// Every window of N×N pixels inside the image (N clamped to its width and height) is scored by
// the sum of |Δ| over its pixels that belong to the mask divided by N²: pixels outside the mask
// count as no error, so a window that straddles the mask's edge is scored by what it holds of the
// mask, never inflated by a few pixels. Non-finite values count as no error here (the gate fails
// every term of a mask holding one). A summed-area table makes it O(pixels) for any N.
LocalError localError(const ImagePair& pair, const LocalRequest& request);

}  // namespace valo::compare
