#pragma once
// Vectorizable cube root, log2, exp2 and pow for FLIP's per-pixel colour pipeline, which runs
// them about ten times per pixel: the C library's scalar calls would dominate it. Each is
// branch-free (selects only), so the loops that call them vectorize. Relative error below 1e-6
// over the ranges FLIP uses, tested against <cmath> in tests/compare/flip_math_test.cpp.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace valo::compare::flipmath {

// x^(1/3) for normal x > 0, with no division: Newton's iteration for the inverse cube root
// y ← y (4 − x y³) / 3 converges quadratically (three steps: 3e-7) from a first guess of −1/3 of the exponent
// (the bit trick of Kahan and of the fast inverse square root; the division by 3 in float so
// that it vectorizes), and x^(1/3) = x · y².
inline float cubeRoot(float x) {
  const auto third = std::int32_t(float(std::bit_cast<std::int32_t>(x)) * (1.0f / 3.0f));
  float y = std::bit_cast<float>(0x54a2fa8c - third);  // within 8 % of x^(−1/3)
  const float x3 = x * (1.0f / 3.0f);
  for (int i = 0; i < 3; ++i) y = y * (4.0f / 3.0f - x3 * (y * y * y));
  return x * (y * y);
}

inline float log2Positive(float x) {  // x normal, > 0
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  int e = int((bits >> 23) & 0xffu) - 127;
  float m = std::bit_cast<float>((bits & 0x7fffffu) | 0x3f800000u);  // [1, 2)
  const bool high = m > 1.41421356f;
  m = high ? 0.5f * m : m;
  e += high ? 1 : 0;
  // log2(m) = 2 atanh(s) / ln 2 with s = (m − 1)/(m + 1), |s| < 0.172: the series to s^9.
  const float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  const float series = 1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9))));
  return float(e) + 2.8853900817779268f * s * series;
}

inline float exp2Of(float z) {  // z in [-126, 127]
  const float n = std::nearbyint(z);
  const float u = (z - n) * 0.6931471805599453f;  // |u| ≤ ln2 / 2: Taylor series to u^7
  const float p =
      1.0f +
      u * (1.0f + u * (0.5f + u * (1.0f / 6 + u * (1.0f / 24 + u * (1.0f / 120 + u * (1.0f / 720 + u / 5040))))));
  return p * std::bit_cast<float>(std::uint32_t(int(n) + 127) << 23);
}

// x^y for x ≥ 0 and y in [0, 1]: 0^y = 0 except 0^0 = 1, as std::pow.
inline float powPositive(float x, float y) {
  const float r = exp2Of(std::max(-126.0f, y * log2Positive(std::max(x, 1.17549435e-38f))));
  return x <= 1.17549435e-38f ? (y == 0.0f ? 1.0f : 0.0f) : r;
}

}  // namespace valo::compare::flipmath
