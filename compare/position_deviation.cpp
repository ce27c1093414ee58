#include "compare/position_deviation.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

// Whether pixel (x, y) of image `from` has a match within `radius` in image `!from`.
bool matched(const ImagePair& pair, bool from, int x, int y, int radius, float threshold) {
  const int w = pair.width(), h = pair.height();
  const std::size_t p = std::size_t(y) * w + x;
  const float r = pair.plane(from, Channel::R)[p], g = pair.plane(from, Channel::G)[p],
              b = pair.plane(from, Channel::B)[p];
  const float *R = pair.plane(!from, Channel::R), *G = pair.plane(!from, Channel::G),
              *B = pair.plane(!from, Channel::B);
  // The pixel itself first: most pixels match there.
  if (std::fabs(R[p] - r) <= threshold && std::fabs(G[p] - g) <= threshold && std::fabs(B[p] - b) <= threshold)
    return true;
  for (int qy = std::max(0, y - radius); qy <= std::min(h - 1, y + radius); ++qy)
    for (int qx = std::max(0, x - radius); qx <= std::min(w - 1, x + radius); ++qx) {
      const std::size_t q = std::size_t(qy) * w + qx;
      if (std::fabs(R[q] - r) <= threshold && std::fabs(G[q] - g) <= threshold && std::fabs(B[q] - b) <= threshold)
        return true;
    }
  return false;
}

}  // namespace

std::array<ShiftCount, 4> positionDeviation(const ImagePair& pair, int radius, double threshold) {
  VALO_DCHECK(radius >= 0, "a shift radius is not negative");
  const int w = pair.width(), h = pair.height();
  const float t = float(threshold);
  using Counts = std::array<std::size_t, 4>;  // failing pixels, then pixels, by Mask value
  tbb::combinable<std::array<Counts, 2>> partial([] { return std::array<Counts, 2>{}; });
  tbb::parallel_for(tbb::blocked_range<int>(0, h), [&](const tbb::blocked_range<int>& rows) {
    auto& [failing, pixels] = partial.local();
    for (int y = rows.begin(); y < rows.end(); ++y)
      for (int x = 0; x < w; ++x) {
        const Mask mask = pair.masks()[std::size_t(y) * w + x];
        if (mask == Mask::Ignored) continue;
        const int m = int(mask);
        ++pixels[m];
        // NaN compares false, so a pixel holding one matches nothing.
        if (!matched(pair, true, x, y, radius, t) || !matched(pair, false, x, y, radius, t)) ++failing[m];
      }
  });
  std::array<Counts, 2> total{};
  partial.combine_each([&](const std::array<Counts, 2>& c) {
    for (int k = 0; k < 2; ++k)
      for (int m = 0; m < 3; ++m) total[k][m] += c[k][m];
  });
  for (int k = 0; k < 2; ++k) total[k][int(Mask::All)] = total[k][0] + total[k][1] + total[k][2];
  std::array<ShiftCount, 4> out{};
  for (int m = 0; m < 4; ++m)
    out[m] = {radius, threshold, total[0][m], total[1][m] ? double(total[0][m]) / double(total[1][m]) : 0.0};
  return out;
}

}  // namespace valo::compare
