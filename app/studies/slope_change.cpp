#include "app/studies/slope_change.hpp"

#include <cmath>

namespace valo::studies {

SlopeChange slopeChange(const std::vector<double>& values, const std::vector<std::int64_t>& region, int width) {
  SlopeChange s;
  const int height = int(values.size() / std::size_t(width));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + 3 * dx >= width || y + 3 * dy >= height) continue;
        std::size_t p[4];
        for (int k = 0; k < 4; ++k) p[k] = std::size_t(y + k * dy) * std::size_t(width) + std::size_t(x + k * dx);
        const std::int64_t first = region[p[0]], second = region[p[2]];
        if (first < 0 || second < 0 || region[p[1]] != first || region[p[3]] != second) continue;
        const double change = std::fabs((values[p[3]] - values[p[2]]) - (values[p[1]] - values[p[0]]));
        if (first != second)
          s.across += change, ++s.acrossCount;
        else
          s.within += change, ++s.withinCount;
      }
  if (s.acrossCount) s.across /= double(s.acrossCount);
  if (s.withinCount) s.within /= double(s.withinCount);
  return s;
}

}  // namespace valo::studies
