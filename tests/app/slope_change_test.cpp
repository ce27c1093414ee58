// The Mach-band measure on constructed images whose answer is known: a piecewise-linear profile
// (Gouraud's kind) changes slope by twice its slope at each edge and not at all inside a region;
// a paraboloid Y = c (x² + y²) changes slope by 4c over any four pixels, edge or not; background
// is left out.
#include <gtest/gtest.h>

#include "app/studies/slope_change.hpp"

namespace valo::studies {
namespace {

constexpr int kW = 60, kH = 20;

// Vertical stripes 10 px wide as regions (stripe 2 background when `hole`).
std::vector<std::int64_t> stripes(bool hole = false) {
  std::vector<std::int64_t> r(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) r[y * kW + x] = hole && x / 10 == 2 ? -1 : x / 10;
  return r;
}

TEST(SlopeChange, ATentProfileChangesSlopeOnlyAtItsEdges) {
  std::vector<double> y(kW * kH);
  // Slope +0.01 in even stripes, -0.01 in odd ones: continuous, its slope discontinuous.
  for (int j = 0; j < kH; ++j)
    for (int x = 0; x < kW; ++x) {
      const int s = x / 10, i = x % 10;
      y[j * kW + x] = s % 2 == 0 ? 0.01 * i : 0.09 - 0.01 * i;
    }
  const SlopeChange c = slopeChange(y, stripes(), kW);
  // Across an edge between b = 9 and c = 10 in stripe terms: (Y_d - Y_c) - (Y_b - Y_a) = -0.01 - 0.01.
  EXPECT_NEAR(c.across, 0.02, 1e-12);
  EXPECT_NEAR(c.within, 0.0, 1e-12);
  EXPECT_EQ(c.acrossCount, std::size_t(5 * kH)) << "five edges, one quadruple each per row";
  EXPECT_NEAR(c.sharpness, 2.0, 1e-9) << "the slope reverses: a change of twice the slope";
}

// The sharpness is contrast-invariant; the change is not. A tent's slope reverses, sharpness 2 (as
// for a ramp turning flat: a change of s over a mean slope of s / 2); a ramp whose slope halves
// (0.02 to 0.01) has sharpness 0.01 / 0.015.
TEST(SlopeChange, SharpnessIsTheSameAtAnyContrast) {
  std::vector<double> y(kW * kH), brighter(kW * kH), halving(kW * kH);
  for (int j = 0; j < kH; ++j)
    for (int x = 0; x < kW; ++x) {
      const int s = x / 10, i = x % 10;
      y[j * kW + x] = s % 2 == 0 ? 0.01 * i : 0.09 - 0.01 * i;
      brighter[j * kW + x] = 5 * y[j * kW + x];
      halving[j * kW + x] = s % 2 == 0 ? 0.02 * (10 * s + i) : 0.02 * 10 * s + 0.01 * i;
    }
  const SlopeChange low = slopeChange(y, stripes(), kW), high = slopeChange(brighter, stripes(), kW);
  EXPECT_NEAR(high.across, 5 * low.across, 1e-12);
  EXPECT_NEAR(high.sharpness, low.sharpness, 1e-9);
  EXPECT_NEAR(slopeChange(halving, stripes(), kW).sharpness, 0.01 / 0.015, 1e-9);
}

TEST(SlopeChange, AParabolaChangesSlopeEverywhereAlike) {
  std::vector<double> y(kW * kH);
  for (int j = 0; j < kH; ++j)
    for (int x = 0; x < kW; ++x) y[j * kW + x] = 1e-3 * (x * x + j * j);
  const SlopeChange c = slopeChange(y, stripes(), kW);
  EXPECT_NEAR(c.across, 4e-3, 1e-12);
  EXPECT_NEAR(c.within, 4e-3, 1e-12);
}

TEST(SlopeChange, BackgroundIsLeftOut) {
  const SlopeChange all = slopeChange(std::vector<double>(kW * kH, 1.0), stripes(), kW);
  const SlopeChange holed = slopeChange(std::vector<double>(kW * kH, 1.0), stripes(true), kW);
  EXPECT_EQ(all.acrossCount, std::size_t(5 * kH));
  EXPECT_EQ(holed.acrossCount, std::size_t(3 * kH)) << "the edges on either side of stripe 2 are gone";
}

}  // namespace
}  // namespace valo::studies
