#include "app/studies/slope_change.hpp"

#include <algorithm>
#include <cmath>

namespace valo::studies {

SlopeChange slopeChange(const std::vector<double>& values, const std::vector<std::int64_t>& region, int width) {
  SlopeChange s;
  std::vector<double> sharpness;
  const int height = int(values.size() / std::size_t(width));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        if (x + 3 * dx >= width || y + 3 * dy >= height) continue;
        std::size_t p[4];
        for (int k = 0; k < 4; ++k) p[k] = std::size_t(y + k * dy) * std::size_t(width) + std::size_t(x + k * dx);
        const std::int64_t first = region[p[0]], second = region[p[2]];
        if (first < 0 || second < 0 || region[p[1]] != first || region[p[3]] != second) continue;
        const double before = values[p[1]] - values[p[0]], after = values[p[3]] - values[p[2]];
        const double change = std::fabs(after - before);
        if (first == second) {
          s.within += change, ++s.withinCount;
          continue;
        }
        s.across += change, ++s.acrossCount;
        if (const double slope = 0.5 * (std::fabs(before) + std::fabs(after)); slope > 0)
          sharpness.push_back(change / slope);
      }
  if (!sharpness.empty()) {
    const auto middle = sharpness.begin() + std::ptrdiff_t(sharpness.size() / 2);
    std::nth_element(sharpness.begin(), middle, sharpness.end());
    s.sharpness = *middle;
  }
  if (s.acrossCount) s.across /= double(s.acrossCount);
  if (s.withinCount) s.within /= double(s.withinCount);
  return s;
}

}  // namespace valo::studies
