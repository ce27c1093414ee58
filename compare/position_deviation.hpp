#pragma once
// Position-deviation tolerance: a pixel passes when a pixel of the other image within R pixels
// matches it, so an edge drawn a pixel away passes where a plain threshold fails it (dEQP's
// intThresholdPositionDeviationCompare, Filament renderdiff's shift radius). The gate reads it as
// `shift(R,T)` (gate.hpp).

#include <cstddef>

#include "compare/image_pair.hpp"

namespace valo::compare {

struct ShiftCount {
  int radius = 0;
  double threshold = 0;
  std::size_t pixels = 0;  // pixels of the mask that fail
  double fraction = 0;     // of the mask's pixels
};

// Pixel p matches pixel q when every one of R, G, B differs by at most T. p fails when no
// reference pixel within Chebyshev distance R of p matches the test pixel at p, or no test pixel
// within R matches the reference pixel at p. dEQP and Filament search one way only (the result's
// pixel in the reference's neighbourhood), which passes a thin line the test left out wherever a
// neighbour of the line matches the background; searching both ways fails it. A non-finite value
// fails its pixel. Neighbourhoods are clipped to the image. Returns the count of each Mask value.
std::array<ShiftCount, 4> positionDeviation(const ImagePair& pair, int radius, double threshold);

}  // namespace valo::compare
