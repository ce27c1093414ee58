#pragma once
// The distribution of |Δ| over a mask on a log scale, for reports (docs/suite.md, "Report"):
// |Δ| = max over R, G, B of |test − ref| per pixel, as the heatmap shows it.
#include <vector>

#include "compare/image_pair.hpp"

namespace valo::compare {

struct ErrorHistogram {
  double log10Min = -7, log10Max = 1;  // the binned range [10^log10Min, 10^log10Max)
  int binsPerDecade = 4;
  std::vector<std::size_t> counts;   // (log10Max − log10Min) · binsPerDecade bins
  std::size_t zero = 0;              // |Δ| = 0 exactly
  std::size_t below = 0, above = 0;  // 0 < |Δ| < 10^log10Min, and |Δ| ≥ 10^log10Max
  std::size_t nonfinite = 0;         // NaN or Inf in either image
};

ErrorHistogram errorHistogram(const ImagePair& pair, Mask mask);

}  // namespace valo::compare
