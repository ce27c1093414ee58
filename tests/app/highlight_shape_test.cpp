// Highlight shape measures on constructed regions whose answer is known in closed form: a
// filled ellipse (area pi a b, centroid its centre, orientation its axis, eccentricity
// sqrt(1 - b²/a²)), a disc (eccentricity 0) and an empty image.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "app/studies/highlight_shape.hpp"

namespace valo::studies {
namespace {

// 1 inside the ellipse of semi-axes a >= b about (cx, cy), its major axis `deg` from +x towards
// +y, 0 elsewhere; sampled at pixel centres.
std::vector<double> ellipse(int w, int h, double cx, double cy, double a, double b, double deg) {
  std::vector<double> v(std::size_t(w) * h, 0.0);
  const double t = deg * std::numbers::pi / 180, c = std::cos(t), s = std::sin(t);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy, u = dx * c + dy * s, q = -dx * s + dy * c;
      v[std::size_t(y) * w + x] = (u * u) / (a * a) + (q * q) / (b * b) <= 1 ? 1.0 : 0.0;
    }
  return v;
}

TEST(HighlightShape, AnEllipseHasItsAreaCentreAxisAndEccentricity) {
  for (const double deg : {0.0, 30.0, -60.0, 90.0}) {
    const HighlightShape s = highlightShape(ellipse(200, 160, 90.3, 70.7, 40, 20, deg), 200, 0.5);
    EXPECT_NEAR(double(s.area), std::numbers::pi * 40 * 20, 0.01 * std::numbers::pi * 40 * 20) << deg;
    // Sampling the boundary at pixel centres moves the centroid by a fraction of a pixel.
    EXPECT_NEAR(s.x, 90.3, 0.15) << deg;
    EXPECT_NEAR(s.y, 70.7, 0.15) << deg;
    EXPECT_NEAR(s.orientationDeg, deg == -60 ? -60 : deg, 0.5) << deg;
    EXPECT_NEAR(s.eccentricity, std::sqrt(1 - 0.25), 0.01) << deg;
  }
}

TEST(HighlightShape, ADiscIsRoundAndNothingHasNoArea) {
  const HighlightShape disc = highlightShape(ellipse(100, 100, 50, 50, 25, 25, 0), 100, 0.5);
  EXPECT_LT(disc.eccentricity, 0.05);
  const HighlightShape none = highlightShape(std::vector<double>(100, 0.25), 10, 0.5);
  EXPECT_EQ(none.area, 0u);
  EXPECT_EQ(none.eccentricity, 0);
}

}  // namespace
}  // namespace valo::studies
