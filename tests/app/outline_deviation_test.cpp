// The outline deviation on constructed masks with a known answer: a circle against its inscribed
// regular polygon (the Hausdorff distance is the sagitta R (1 - cos(pi / n))), and equal masks.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "app/studies/outline_deviation.hpp"

namespace valo::studies {
namespace {

constexpr int kSize = 260;
constexpr double kCentre = 130.2, kRadius = 100;

std::vector<std::uint8_t> circle() {
  std::vector<std::uint8_t> m(kSize * kSize, 0);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) m[y * kSize + x] = std::hypot(x + 0.5 - kCentre, y + 0.5 - kCentre) <= kRadius;
  return m;
}

// The regular n-gon inscribed in circle(): inside every side's half-plane.
std::vector<std::uint8_t> polygon(int n) {
  std::vector<std::uint8_t> m(kSize * kSize, 0);
  const double apothem = kRadius * std::cos(std::numbers::pi / n);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      bool inside = true;
      for (int k = 0; k < n && inside; ++k) {
        const double t = (2 * k + 1) * std::numbers::pi / n;  // the side's outward normal
        inside = (x + 0.5 - kCentre) * std::cos(t) + (y + 0.5 - kCentre) * std::sin(t) <= apothem;
      }
      m[y * kSize + x] = inside;
    }
  return m;
}

TEST(OutlineDeviation, APolygonDeviatesFromItsCircleByTheSagitta) {
  for (const int n : {8, 12, 20}) {
    const OutlineDeviation d = outlineDeviation(circle(), polygon(n), kSize);
    const double sagitta = kRadius * (1 - std::cos(std::numbers::pi / n));
    EXPECT_NEAR(d.hausdorffPx, sagitta, 1.0) << n << "-gon";
    EXPECT_GT(d.differing, std::size_t(n)) << n << "-gon";
  }
}

TEST(OutlineDeviation, EqualMasksDoNotDeviate) {
  const OutlineDeviation d = outlineDeviation(circle(), circle(), kSize);
  EXPECT_EQ(d.differing, 0u);
  EXPECT_EQ(d.hausdorffPx, 0);
}

}  // namespace
}  // namespace valo::studies
