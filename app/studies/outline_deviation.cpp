#include "app/studies/outline_deviation.hpp"

#include <algorithm>
#include <cmath>

namespace valo::studies {

OutlineDeviation outlineDeviation(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, int width,
                                  int searchPx) {
  OutlineDeviation d;
  const int height = int(a.size() / std::size_t(width));
  // The distance from (x, y) to the nearest pixel of `mask`, searched in growing square rings.
  const auto nearest = [&](const std::vector<std::uint8_t>& mask, int x, int y) {
    double best = searchPx;
    for (int r = 1; r <= searchPx && r < best + 1; ++r)
      for (int j = std::max(0, y - r); j <= std::min(height - 1, y + r); ++j)
        for (int i = std::max(0, x - r); i <= std::min(width - 1, x + r); ++i)
          if ((std::abs(i - x) == r || std::abs(j - y) == r) && mask[std::size_t(j) * width + i])
            best = std::min(best, std::hypot(i - x, j - y));
    return best;
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      if (bool(a[p]) == bool(b[p])) continue;
      ++d.differing;
      d.hausdorffPx = std::max(d.hausdorffPx, nearest(a[p] ? b : a, x, y));
    }
  return d;
}

}  // namespace valo::studies
