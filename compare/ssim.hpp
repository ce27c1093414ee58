#pragma once
// SSIM (Wang, Bovik, Sheikh, Simoncelli, "Image quality assessment: from error visibility to
// structural similarity", IEEE TIP 2004) on luminance: an 11×11 Gaussian window with σ = 1.5,
// K1 = 0.01, K2 = 0.03 and dynamic range L = 1, evaluated in double. Like the authors' reference
// implementation only windows lying wholly inside the image count ("valid" filtering), so the
// SSIM map has no values within 5 pixels of the border.

#include <array>
#include <cstddef>

#include "compare/image_pair.hpp"

namespace valo::compare {

struct SsimMean {
  double mean = 0;         // NaN when no pixel of the mask has a valid window, or any window holds NaN/Inf
  std::size_t pixels = 0;  // pixels with a valid window
};

// Mean SSIM over the pixels of each mask (indexed by the Mask value); a pixel belongs to the mask
// of its window's centre.
std::array<SsimMean, 4> meanSsim(const ImagePair& pair);

}  // namespace valo::compare
