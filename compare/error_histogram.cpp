#include "compare/error_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace valo::compare {

ErrorHistogram errorHistogram(const ImagePair& pair, Mask mask) {
  ErrorHistogram h;
  const int bins = int(std::lround((h.log10Max - h.log10Min) * h.binsPerDecade));
  h.counts.assign(std::size_t(bins), 0);
  const Mask* masks = pair.masks();
  for (std::size_t p = 0; p < pair.pixels(); ++p) {
    if (masks[p] == Mask::Ignored || (mask != Mask::All && masks[p] != mask)) continue;
    float d = 0;
    bool finite = true;
    for (Channel c : {Channel::R, Channel::G, Channel::B}) {
      const float a = pair.plane(false, c)[p], b = pair.plane(true, c)[p];
      finite = finite && std::isfinite(a) && std::isfinite(b);
      d = std::max(d, std::fabs(b - a));
    }
    if (!finite) {
      ++h.nonfinite;
      continue;
    }
    if (d == 0) {
      ++h.zero;
      continue;
    }
    const double bin = std::floor((std::log10(double(d)) - h.log10Min) * h.binsPerDecade);
    if (bin < 0)
      ++h.below;
    else if (bin >= bins)
      ++h.above;
    else
      ++h.counts[std::size_t(bin)];
  }
  return h;
}

}  // namespace valo::compare
