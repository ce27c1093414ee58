// The lanes' float pow (exp2(n log2 x), as GLSL defines pow) against std::pow in double, over the
// bases the lighting passes it: [2^(-125/n), 1] and a little above 1 (a dot product of unit
// vectors rounds up), for exponents from 1 to the stress catalogue's 10^4. The bounds are
// docs/realtime.md's: 1e-7 absolutely, 2e-5 relatively. The double pow (valo's own, the same bits
// at every instruction set) against glibc's, which is within 0.52 ulp of x^n.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scene/lanes.hpp"

namespace valo::scene {
namespace {

TEST(Lanes, FloatPowIsWithinItsStatedErrorOfDoublePow) {
  std::mt19937 rng(7);
  for (const float n : {1.0f, 2.0f, 10.0f, 60.0f, 100.0f, 1000.0f, 10000.0f}) {
    const double lo = std::exp2(-125.0 / n);
    std::uniform_real_distribution<double> base(lo, 1.0 + 1e-6);
    double worstAbs = 0, worstRel = 0;
    float worstX = 0;
    for (int round = 0; round < 20000; ++round) {
      Lanes<float> x;
      for (int k = 0; k < kLanes; ++k) x[k] = float(base(rng));
      if (round == 0)
        x[0] = float(lo) * 1.0001f, x[1] = 1.0f, x[2] = std::max(0.5f, float(0.5 * (lo + 1))),
        x[3] = std::nextafter(1.0f, 0.0f);
      const Lanes<float> r = powLanes(x, n);
      for (int k = 0; k < kLanes; ++k) {
        const double exact = std::pow(double(x[k]), double(n));
        ASSERT_TRUE(std::isfinite(r[k])) << "x = " << x[k] << ", n = " << n;
        const double abs = std::abs(double(r[k]) - exact), rel = abs / exact;
        if (rel > worstRel) worstRel = rel, worstX = x[k];
        worstAbs = std::max(worstAbs, abs);
      }
    }
    EXPECT_LE(worstAbs, 1e-7) << "n = " << n;
    // Relative: float's rounding of y = n log2 x alone is |y| 2^-24, up to 7.5e-6 at y = -125.
    EXPECT_LE(worstRel, 2e-5) << "n = " << n << ", at x = " << worstX;
  }
}

TEST(Lanes, FloatPowOfOneIsOne) {
  for (const float n : {1.0f, 60.0f, 10000.0f}) {
    const Lanes<float> r = powLanes(Lanes<float>{} + 1.0f, n);
    for (int k = 0; k < kLanes; ++k) EXPECT_EQ(r[k], 1.0f) << "n = " << n;
  }
}

// Sixteen float lanes (the rasterizer's per-pixel spans at AVX-512) give each lane what eight do:
// the float pow bit for bit, and the lanes' bits of a mask. Only the builds that compile them, a
// native build for AVX-512 (scene/isa.hpp, kWideRegisters), have them.
#if defined(__AVX512F__)
TEST(Lanes, SixteenFloatLanesGiveWhatEightGive) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> base(1e-3f, 1.0f);
  for (int round = 0; round < 1000; ++round) {
    Lanes<float, 16> x;
    for (int k = 0; k < 16; ++k) x[k] = base(rng);
    const float n = float(1 + round % 200);
    const Lanes<float, 16> wide = powLanes(x, n);
    const Lanes<float> low = powLanes(Lanes<float>(__builtin_shufflevector(x, x, 0, 1, 2, 3, 4, 5, 6, 7)), n);
    const Lanes<float> high = powLanes(Lanes<float>(__builtin_shufflevector(x, x, 8, 9, 10, 11, 12, 13, 14, 15)), n);
    for (int k = 0; k < 16; ++k) {
      const float eight = k < 8 ? low[k] : high[k - 8];
      ASSERT_EQ(std::bit_cast<std::uint32_t>(wide[k]), std::bit_cast<std::uint32_t>(eight))
          << "x = " << x[k] << ", n = " << n << ", lane " << k;
    }
    const LaneMask<float, 16> mask = x > 0.5f;
    unsigned expected = 0;
    for (int k = 0; k < 16; ++k) expected |= unsigned(x[k] > 0.5f) << k;
    ASSERT_EQ(laneBits(mask), expected) << "round " << round;
  }
}
#endif

// laneBits, in whichever form the build's target gives it (one instruction, a register's sign
// bits at a time, or SSE2's four or two lanes at a time), against the lanes read one by one, for
// each lane shape the kernels pass it; and maskOfBits gives the mask back.
template <typename T, int W>
void laneBitsAreTheSetLanes(const char* type) {
  std::mt19937 rng(3);
  for (unsigned round = 0; round < 1000; ++round) {
    LaneMask<T, W> mask{};
    unsigned expected = 0;
    for (int k = 0; k < W; ++k) {
      const bool set = (rng() & 1) != 0;
      mask[k] = set ? -1 : 0;
      expected |= unsigned(set) << k;
    }
    ASSERT_EQ(laneBits(mask), expected) << type << " x " << W << ", round " << round;
    const LaneMask<T, W> back = maskOfBits<T, W>(expected);
    for (int k = 0; k < W; ++k) ASSERT_EQ(back[k], mask[k]) << type << " x " << W << ", lane " << k;
  }
}
TEST(Lanes, LaneBitsAreTheLanesThatAreSet) {
  laneBitsAreTheSetLanes<float, 8>("float");
  laneBitsAreTheSetLanes<double, 8>("double");
  laneBitsAreTheSetLanes<double, 4>("double");
}

// How many units in the last place of `b` a and b are apart.
double ulpsApart(double a, double b) { return std::abs(a - b) / (std::nextafter(b, 2 * b) - b); }

// Over the bases the reference passes (scene/lighting_lanes.hpp): from 2^(-1021/n), where x^n
// is still normal, to a little above 1, evenly in x and in log x (which reaches the large
// |n ln x| where a power's rounding grows), for exponents from 0.5 to 10^4.
TEST(Lanes, DoublePowIsWithinTwoUlpOfGlibcs) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst = 0, worstX = 0, worstN = 0;
  for (int round = 0; round < 40000; ++round) {
    const double n = round % 5 == 0 ? 0.5 + 10 * unit(rng) : std::exp(std::log(1e4) * unit(rng));
    const double lo = std::max(std::exp2(-1021.0 / n), std::numeric_limits<double>::min());
    Lanes<double> x;
    for (int k = 0; k < kLanes; ++k) {
      const double v = k % 2 == 0 ? lo + (1.0 + 1e-12 - lo) * unit(rng) : lo * std::pow(1.0 / lo, unit(rng));
      x[k] = std::max(lo, v);
    }
    const Lanes<double> r = powLanes(x, n);
    for (int k = 0; k < kLanes; ++k) {
      const double expected = std::pow(x[k], n);
      if (expected < std::numeric_limits<double>::min()) continue;  // outside the stated range
      const double apart = ulpsApart(r[k], expected);
      if (!(apart <= worst)) worst = apart, worstX = x[k], worstN = n;
    }
  }
  EXPECT_LE(worst, 2.0) << "at x = " << worstX << ", n = " << worstN;
}

TEST(Lanes, DoublePowOfOneIsOneAndOfAnyBaseToZeroIsOne) {
  for (const double n : {0.5, 1.0, 60.0, 10000.0}) {
    const Lanes<double> r = powLanes(Lanes<double>{} + 1.0, n);
    for (int k = 0; k < kLanes; ++k) EXPECT_EQ(r[k], 1.0) << "n = " << n;
  }
  const Lanes<double> x = {1e-300, 1e-10, 0.25, 0.5, 0.75, 0.999, 1.0, 1.0 + 1e-15};
  const Lanes<double> r = powLanes(x, 0.0);
  for (int k = 0; k < kLanes; ++k) EXPECT_EQ(r[k], 1.0) << "x = " << x[k];
}

}  // namespace
}  // namespace valo::scene
