// FLIP's vectorizable cube root, log2, exp2 and pow against <cmath>, in double, over log-spaced
// arguments covering (and well beyond) the ranges FLIP's colour pipeline gives them.
#include <cmath>

#include <gtest/gtest.h>

#include "compare/flip_math.hpp"

namespace valo::compare::flipmath {
namespace {

// 2^(k / 64) for exponents from lo to hi: every mantissa region many times over.
template <class Check>
void overPowersOfTwo(int lo, int hi, Check check) {
  for (int k = lo * 64; k <= hi * 64; ++k) check(float(std::exp2(k / 64.0)) * 1.0000123f);
}

TEST(FlipMath, CubeRootWithinOnePartInAMillion) {
  double worst = 0;
  overPowersOfTwo(-120, 120, [&](float x) {
    const double exact = std::cbrt(double(x));
    worst = std::max(worst, std::fabs(double(cubeRoot(x)) - exact) / exact);
  });
  EXPECT_LT(worst, 1e-6) << "largest relative error of cubeRoot against std::cbrt";
}

TEST(FlipMath, Log2WithinOnePartInAMillionOfItsMagnitudeOrOne) {
  double worst = 0;
  overPowersOfTwo(-120, 120, [&](float x) {
    const double exact = std::log2(double(x));
    worst = std::max(worst, std::fabs(double(log2Positive(x)) - exact) / std::max(1.0, std::fabs(exact)));
  });
  EXPECT_LT(worst, 1e-6) << "largest error of log2Positive against std::log2, relative above 1";
}

TEST(FlipMath, Exp2WithinOnePartInAMillion) {
  double worst = 0;
  for (int k = -126 * 256; k <= 126 * 256; ++k) {
    const float z = float(k) / 256.0f + 0.00123f;
    const double exact = std::exp2(double(z));
    worst = std::max(worst, std::fabs(double(exp2Of(z)) - exact) / exact);
  }
  EXPECT_LT(worst, 1e-6) << "largest relative error of exp2Of against std::exp2";
}

// x^y = 2^(y log2 x): float's rounding of the exponent y log2 x alone is a relative error of
// up to 6e-8 · |y log2 x| in the result, so the error is measured against max(1, |y log2 x|).
TEST(FlipMath, PowWithinOnePartInAMillionPerUnitOfItsExponentAndExactAtZero) {
  double worst = 0;
  for (float y = 0.0f; y <= 1.0f; y += 1.0f / 64)
    overPowersOfTwo(-100, 8, [&](float x) {
      const double exact = std::pow(double(x), double(y));
      const double scale = std::max(1.0, std::fabs(double(y) * std::log2(double(x))));
      worst = std::max(worst, std::fabs(double(powPositive(x, y)) - exact) / exact / scale);
    });
  EXPECT_LT(worst, 1e-6) << "largest relative error of powPositive against std::pow, per unit of |y log2 x| above 1";
  EXPECT_EQ(powPositive(0.0f, 0.7f), 0.0f);
  EXPECT_EQ(powPositive(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(powPositive(0.5f, 0.0f), 1.0f);
}

}  // namespace
}  // namespace valo::compare::flipmath
