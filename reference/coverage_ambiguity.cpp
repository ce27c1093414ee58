#include "reference/coverage_ambiguity.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace valo::reference {

std::vector<std::uint8_t> ambiguousCoverage(const Reference& reference, int width, int height,
                                            const std::vector<std::uint8_t>& candidates, double delta) {
  if (candidates.size() != std::size_t(width) * height)
    throw std::invalid_argument("ambiguousCoverage: one candidate byte a pixel");
  const double d = delta / std::sqrt(2.0);
  const std::array<std::array<double, 2>, 8> offsets = {
      {{delta, 0}, {-delta, 0}, {0, delta}, {0, -delta}, {d, d}, {d, -d}, {-d, d}, {-d, -d}}};
  std::vector<std::uint8_t> ambiguous(candidates.size(), 0);
  tbb::parallel_for(0, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * width + x;
      if (!candidates[p]) continue;
      const double cx = x + 0.5, cy = y + 0.5;
      const bool covered = reference.probe(cx, cy).has_value();
      for (const auto& [ox, oy] : offsets)
        if (reference.probe(cx + ox, cy + oy).has_value() != covered) {
          ambiguous[p] = 1;
          break;
        }
    }
  });
  return ambiguous;
}

}  // namespace valo::reference
