#include "compare/local_error.hpp"

#include <algorithm>
#include <cmath>

#include "compare/error_stats.hpp"

namespace valo::compare {

LocalError localError(const ImagePair& pair, const LocalRequest& request) {
  VALO_DCHECK(request.size >= 1, "a local window is at least one pixel");
  const int w = pair.width(), h = pair.height();
  LocalError out;
  out.size = request.size;
  if (w == 0 || h == 0) return out;
  const int nx = std::min(request.size, w), ny = std::min(request.size, h);
  // The summed-area table, one row and one column of zeros ahead: S(x, y) sums [0, x) × [0, y).
  const std::size_t stride = std::size_t(w) + 1;
  std::vector<double> sat(stride * (std::size_t(h) + 1), 0.0);
  const Mask* masks = pair.masks();
  const bool pooled = request.channel == kPooled;
  for (int y = 0; y < h; ++y) {
    double row = 0;
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      double e = 0;
      if (masks[p] != Mask::Ignored && (request.mask == Mask::All || masks[p] == request.mask)) {
        if (pooled) {
          for (Channel c : {Channel::R, Channel::G, Channel::B})
            e += std::fabs(pair.plane(true, c)[p] - pair.plane(false, c)[p]);
          e /= 3;
        } else {
          const Channel c = Channel(request.channel);
          e = std::fabs(pair.plane(true, c)[p] - pair.plane(false, c)[p]);
        }
        if (!std::isfinite(e)) e = 0;
      }
      row += e;
      sat[(y + 1) * stride + x + 1] = sat[y * stride + x + 1] + row;
    }
  }
  double worst = -1;
  for (int y = 0; y + ny <= h; ++y)
    for (int x = 0; x + nx <= w; ++x) {
      const double sum =
          sat[(y + ny) * stride + x + nx] - sat[y * stride + x + nx] - sat[(y + ny) * stride + x] + sat[y * stride + x];
      if (sum > worst) worst = sum, out.x = x, out.y = y;
    }
  out.mean = std::max(worst, 0.0) / (double(request.size) * request.size);
  return out;
}

}  // namespace valo::compare
