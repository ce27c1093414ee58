#pragma once
// SIMD lanes: kLanes values at once through the compiler's vector extensions (GCC, Clang), which
// map them onto the target's vector registers or split them where those are narrower. Eight
// floats (the rasterizer's pixels, sixteen in its per-pixel stage at AVX-512) or eight doubles
// (the reference's). Every lane does the arithmetic a scalar would, in the same order, so a
// lane's result is the scalar's.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <glm/glm.hpp>

namespace valo::scene {

inline constexpr int kLanes = 8;

// W values of type T: kLanes, or half of them for a kernel that runs a register at a time where
// kLanes are split (kSplitLanes, below). Each width is spelled out: GCC ignores vector_size on a
// type that depends on a template parameter.
template <typename T, int W>
struct LaneTypes;
template <>
struct LaneTypes<float, 8> {
  using Value = float __attribute__((vector_size(32)));
  using Mask = std::int32_t __attribute__((vector_size(32)));  // -1 (true) or 0 per lane
};
// Sixteen floats: one AVX-512 register, the rasterizer's per-pixel spans where its loops have one.
template <>
struct LaneTypes<float, 16> {
  using Value = float __attribute__((vector_size(64)));
  using Mask = std::int32_t __attribute__((vector_size(64)));
};
template <>
struct LaneTypes<double, 8> {
  using Value = double __attribute__((vector_size(64)));
  using Mask = std::int64_t __attribute__((vector_size(64)));
};
template <>
struct LaneTypes<double, 4> {
  using Value = double __attribute__((vector_size(32)));
  using Mask = std::int64_t __attribute__((vector_size(32)));
};
template <typename T, int W = kLanes>
using Lanes = typename LaneTypes<T, W>::Value;
template <typename T, int W = kLanes>
using LaneMask = typename LaneTypes<T, W>::Mask;

// Eight doubles on AVX2 are two registers. GCC 12 splits such a vector's arithmetic and bitwise
// operations into the target's registers, but evaluates its comparisons and `mask ? a : b` lane by
// lane, in scalars and branches, and moves its lanes through memory. The double lanes' hot loops
// (the reference's intersections and lighting) compare and choose through the functions below,
// which work register by register where a vector is wider than the target's (a native build for
// AVX or AVX2), and are the plain operators elsewhere. Long chains of operations (the double
// powLanes, the analytic shapes' intersections and normals) run on each half as a vector of
// kLanes / 2 (LaneTypes), which keeps them in registers: 25 % off the exact sphere's frame.
#if defined(__AVX__) && !defined(__AVX512F__)
template <typename V>
inline constexpr bool kSplitLanes = sizeof(V) == 64;  // two 32-byte registers
#else
template <typename V>
inline constexpr bool kSplitLanes = false;
#endif

// A vector's first four lanes and its last four, and the vector of low's lanes then high's. The
// join is written as two stores: GCC 12 assembles a vector wider than the target's registers (a
// shuffle, or a broadcast, of its lanes) a lane at a time in memory and reads it back a register
// at a time, each read a failed store-to-load forwarding.
template <typename V>
[[gnu::always_inline]] inline auto lowHalf(V v) {
  static_assert(kLanes == 8);
  return __builtin_shufflevector(v, v, 0, 1, 2, 3);
}
template <typename V>
[[gnu::always_inline]] inline auto highHalf(V v) {
  return __builtin_shufflevector(v, v, 4, 5, 6, 7);
}
template <typename H>
[[gnu::always_inline]] inline auto joinHalves(H low, H high) {
  auto joined = __builtin_shufflevector(low, high, 0, 1, 2, 3, 4, 5, 6, 7);  // its type; overwritten
  std::memcpy(&joined, &low, sizeof low);
  std::memcpy(reinterpret_cast<char*>(&joined) + sizeof low, &high, sizeof high);
  return joined;
}

// op on the low and the high halves of its operands, joined: a vector (or mask) of the same lanes.
template <typename Op, typename... V>
[[gnu::always_inline]] inline auto byHalves(Op op, V... operands) {
  return joinHalves(op(lowHalf(operands)...), op(highHalf(operands)...));
}

// Every lane v: `v − 0` is v exactly, also for −0 (`0 + v` is not, so the compiler must add).
// Where the lanes are split, a register's worth is broadcast and joined to itself.
template <typename T, int W = kLanes>
[[gnu::always_inline]] inline Lanes<T, W> broadcast(T v) {
  if constexpr (kSplitLanes<Lanes<T, W>>) {
    const Lanes<T, W / 2> half = v - Lanes<T, W / 2>{};
    return joinHalves(half, half);
  } else {
    return v - Lanes<T, W>{};
  }
}

// A portable build's kernels are parsed for its baseline (scene/isa.hpp), whose comparisons give
// masks of integer lanes; a 64-byte vector's comparisons at x86-64-v4 give AVX-512's mask
// registers instead, and GCC 12 evaluates two such comparisons combined (`a > b & a < c`, folded
// into one mask) lane by lane in scalars. The barrier keeps each comparison's mask a vector of
// its own, which is then combined as integers (docs/performance.md, "Instruction sets").
#if defined(VALO_ISA_LEVELS) && defined(__has_builtin)
#if __has_builtin(__builtin_assoc_barrier)
#define VALO_MASK_BARRIER 1
#endif
#endif
template <typename V, typename Op>
[[gnu::always_inline]] inline auto compareLanes(V a, V b, Op op) {
  if constexpr (kSplitLanes<V>) {
    return byHalves(op, a, b);
  } else {
#if defined(VALO_MASK_BARRIER)
    if constexpr (sizeof(V) == 64) return __builtin_assoc_barrier(op(a, b));
#endif
    return op(a, b);
  }
}
// a < b, a <= b, a > b, a >= b, a == b, a != b per lane (-1 or 0); b may be one value for every lane.
template <typename V, typename S>
[[gnu::always_inline]] inline auto less(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x < y; });
}
template <typename V, typename S>
[[gnu::always_inline]] inline auto lessEqual(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x <= y; });
}
template <typename V, typename S>
[[gnu::always_inline]] inline auto greater(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x > y; });
}
template <typename V, typename S>
[[gnu::always_inline]] inline auto greaterEqual(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x >= y; });
}
template <typename V, typename S>
[[gnu::always_inline]] inline auto equal(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x == y; });
}
template <typename V, typename S>
[[gnu::always_inline]] inline auto notEqual(V a, S b) {
  return compareLanes(a, b - V{}, [](auto x, auto y) { return x != y; });
}

// mask ? a : b per lane, for a mask of -1 or 0 lanes: by its bits where the vector is split, and
// for a portable build's 64-byte vectors, whose `?:` GCC 12 evaluates lane by lane at x86-64-v3
// and through a mask register at v4 (compareLanes above).
template <typename V, typename M>
[[gnu::always_inline]] inline V choose(M mask, V a, V b) {
#if defined(VALO_ISA_LEVELS)
  constexpr bool byBits = sizeof(V) == 64;
#else
  constexpr bool byBits = kSplitLanes<V>;
#endif
  if constexpr (byBits)
    return V((M(a) & mask) | (M(b) & ~mask));
  else
    return mask ? a : b;
}

template <typename V>
[[gnu::always_inline]] inline V sqrtLanes(V v) {
#if defined(__AVX__)
  if constexpr (kSplitLanes<V> && sizeof(v[0]) == 8)
    return byHalves([](auto x) { return decltype(x)(_mm256_sqrt_pd(__m256d(x))); }, v);
#endif
  V r{};
#pragma omp simd
  for (int i = 0; i < int(sizeof(V) / sizeof(v[0])); ++i) r[i] = std::sqrt(v[i]);
  return r;
}

// a · b + c per lane (or for one value), rounded once (IEEE 754 fusedMultiplyAdd): the same value
// on every machine, one instruction where it has FMA. The build turns off the compiler's own
// contraction, which would depend on how it schedules the code; valo fuses where it says so.
template <typename V>
[[gnu::always_inline]] inline V fmaLanes(V a, V b, V c) {
  if constexpr (std::is_floating_point_v<V>) {
    return std::fma(a, b, c);
  } else {
#if defined(__FMA__)
    if constexpr (sizeof(V) == 32 && sizeof(a[0]) == 4) return V(_mm256_fmadd_ps(__m256(a), __m256(b), __m256(c)));
    if constexpr (sizeof(V) == 32 && sizeof(a[0]) == 8) return V(_mm256_fmadd_pd(__m256d(a), __m256d(b), __m256d(c)));
#endif
#if defined(__AVX512F__)
    if constexpr (sizeof(V) == 64 && sizeof(a[0]) == 4) return V(_mm512_fmadd_ps(__m512(a), __m512(b), __m512(c)));
    if constexpr (sizeof(V) == 64 && sizeof(a[0]) == 8) return V(_mm512_fmadd_pd(__m512d(a), __m512d(b), __m512d(c)));
#elif defined(__FMA__)
    if constexpr (sizeof(V) == 64 && sizeof(a[0]) == 8) {
      const auto fma = [](auto x, auto y, auto z) {
        return decltype(x)(_mm256_fmadd_pd(__m256d(x), __m256d(y), __m256d(z)));
      };
      return byHalves(fma, a, b, c);
    }
#endif
    // Portable builds: the lanes written out for floats, which the compiler joins into one
    // instruction where the loop is compiled for FMA (scene/isa.hpp), and a simd loop for doubles.
    V r{};
    if constexpr (sizeof(a[0]) == 4) {
      [&]<std::size_t... i>(std::index_sequence<i...>) { ((r[i] = std::fma(a[i], b[i], c[i])), ...); }
      (std::make_index_sequence<sizeof(V) / sizeof(a[0])>{});
    } else {
#pragma omp simd
      for (int i = 0; i < int(sizeof(V) / sizeof(a[0])); ++i) r[i] = std::fma(a[i], b[i], c[i]);
    }
    return r;
  }
}

// x^n per lane in float, for x > 0 and a normal result, as GLSL defines pow: exp2(n · log2(x))
// (GLSL 4.60 §8.2; its precision is "inherited from exp2 and log2", §4.7.1), which is how GPUs
// and llvmpipe evaluate it. log2 and exp2 are Cephes' logf and exp2f polynomials (Moshier,
// "Methods and Programs for Mathematical Functions", 1989), a few ulp each. For x <= 1 and
// n <= 10^4 the result is within 1e-7 of x^n, and within 2e-5 relatively: float's rounding of
// n log2 x is what grows with the exponent (tests/scene/lanes_test.cpp). It needs no special
// cases (a GPU makes none), which is what made libmvec's powf the frame's most costly call.
// The polynomials are evaluated by Estrin's scheme with fused multiply-adds (Knuth, TAOCP vol. 2,
// §4.6.4): depth 4 each instead of Horner's 9 and 7 dependent multiply-add pairs, since a pixel's
// lighting is one chain of dependent operations and its latency, not the arithmetic, is its cost.
template <int W>
[[gnu::always_inline]] inline Lanes<float, W> powFloats(Lanes<float, W> x, float n) {
  using F = Lanes<float, W>;
  using I = LaneMask<float, W>;
  // Sixteen floats only where they are one register (scene/isa.hpp, kWideRegisters): the split
  // helpers above take eight lanes apart.
  static_assert(W == kLanes || !kSplitLanes<F>);
  const auto c = [](float v) { return broadcast<float, W>(v); };
  // x = 2^e m with m in [sqrt(1/2), sqrt(2)): log2 x = e + log2(1 + f), f = m - 1.
  const I bits = I(x);
  I e = ((bits >> 23) & 0xff) - 127;
  F m = F((bits & 0x007fffff) | 0x3f800000);
  const I high = m > 1.41421356f;
  e -= high;  // high is -1 where m is halved
  m = high ? m * 0.5f : m;
  // ln(1 + f) = f - f^2/2 + f^3 p(f), p of degree 8.
  const F f = m - 1.0f, f2 = f * f, f4 = f2 * f2, f8 = f4 * f4;
  const F p01 = fmaLanes(f, c(-2.4999993993e-1f), c(3.3333331174e-1f));
  const F p23 = fmaLanes(f, c(-1.6668057665e-1f), c(2.0000714765e-1f));
  const F p45 = fmaLanes(f, c(-1.2420140846e-1f), c(1.4249322787e-1f));
  const F p67 = fmaLanes(f, c(-1.1514610310e-1f), c(1.1676998740e-1f));
  const F p03 = fmaLanes(f2, p23, p01), p47 = fmaLanes(f2, p67, p45);
  const F p = fmaLanes(f8, c(7.0376836292e-2f), fmaLanes(f4, p47, p03));
  const F ln1p = f + fmaLanes(p * f, f2, -0.5f * f2);
  const F y = n * fmaLanes(ln1p, c(1.44269504089f), __builtin_convertvector(e, F));
  // 2^y = 2^i 2^g with i = round(y) and g in [-1/2, 1/2]; y is clamped to float's normal range.
  const F clamped = y < -126.0f ? c(-126.0f) : y > 127.0f ? c(127.0f) : y;
  const I i = __builtin_convertvector(clamped + 127.5f, I) - 127;  // positive before truncation: floor
  const F g = clamped - __builtin_convertvector(i, F), g2 = g * g, g4 = g2 * g2;
  // 2^g = 1 + g r(g), the 1 added last (as Horner's last step does), so it takes one rounding.
  const F r01 = fmaLanes(g, c(2.402264791363012e-1f), c(6.931472028550421e-1f));
  const F r23 = fmaLanes(g, c(9.618437357674640e-3f), c(5.550332471162809e-2f));
  const F r45 = fmaLanes(g, c(1.535336188319500e-4f), c(1.339887440266574e-3f));
  const F q = fmaLanes(g, fmaLanes(g4, r45, fmaLanes(g2, r23, r01)), c(1.0f));
  return q * F((i + 127) << 23);
}
inline Lanes<float> powLanes(Lanes<float> x, float n) { return powFloats<kLanes>(x, n); }
// Sixteen lanes: a template, compiled only where called (scene/isa.hpp, kWideRegisters).
template <typename F>
requires std::is_same_v<F, Lanes<float, 16>> F powLanes(F x, float n) { return powFloats<16>(x, n); }

// x^n per lane in double, for x > 0 normal and a normal result: exp(n ln x), valo's own so that
// every machine and instruction set computes the same bits (a vector math library picks its
// variants by machine) from +, -, *, / and fused multiply-adds alone. A power's rounding error
// grows with its exponent: an error d in n ln x is a relative error d in x^n, and n ln x reaches
// -708. So ln x and n ln x are carried as double-double sums hi + lo (Dekker, "A floating-point
// technique for extending the available precision", 1971): the result was within 1.4 ulp of x^n
// over 3.2 million random cases, and tests/scene/lanes_test.cpp holds it within 2 ulp of glibc's.
//   ln x = e ln 2 + ln m, x = 2^e m, m in [sqrt(1/2), sqrt(2)), and ln m = 2 atanh(s) with
//   s = (m - 1)/(m + 1), |s| < 0.172: 2s + 2s^3/3 + 2s^5/5 + ... + 2s^25/25 (the next term is
//   below 2^-70 of ln m). exp(y) = 2^k exp(r), k = round(y / ln 2), |r| <= ln(2)/2, by Taylor's
//   series to r^13 (the rest is below 2^-57).
// The lanes' exponents and scales are made from the bits: AVX2 has no conversion between 64-bit
// integers and doubles. D is a vector of doubles, I and U the signed and unsigned 64-bit lanes of
// its width.
template <typename D, typename I, typename U>
[[gnu::always_inline]] inline D powDoubles(D x, double n) {
  const auto c = [](double v) { return v - D{}; };
  constexpr double ln2Hi = 0x1.62e42fee00000p-1, ln2Lo = 0x1.a39ef35793c76p-33;  // fdlibm's split
  constexpr double twoThirdsHi = 0x1.5555555555555p-1, twoThirdsLo = 0x1.5555555555555p-55;
  constexpr double roundingShift = 0x1.8p52;  // adding it rounds |v| < 2^51 to an integer
  // x = 2^e m: m's mantissa is x's, and where it is above sqrt(2)'s, m is halved and e grows by 1.
  const U bits = U(x);
  const U mantissa = bits & 0x000fffffffffffffu;
  const U high = U(greater(I(mantissa), 0x6a09e667f3bcdL));  // all ones where m > sqrt(2)
  const D e = D(((bits >> 52) - high) | 0x4330000000000000u) - c(0x1p52 + 1023.0);
  const D m = D((mantissa | 0x3ff0000000000000u) + (high & 0xfff0000000000000u));
  // s + sLo = f / u, f = m - 1 (exact: Sterbenz), u = m + 1 + uLo (Knuth's TwoSum); the
  // division's remainder f - s u is exact as a fused multiply-add.
  const D f = m - 1.0, u = m + 1.0, uv = u - m;
  const D uLo = (m - (u - uv)) + (1.0 - uv);
  const D s = f / u;
  const D sLo = (fmaLanes(-s, u, f) - s * uLo) / u;
  // 2s^3/3 as t + tLo; the rest of the series, 2s^5 (1/5 + s^2/7 + ... + s^20/25), by Estrin's scheme.
  const D s2 = s * s, s2Lo = fmaLanes(s, s, -s2);
  const D s3 = s2 * s, s3Lo = fmaLanes(s2, s, -s3) + s2Lo * s;
  const D t = s3 * twoThirdsHi;
  const D tLo = fmaLanes(s3, c(twoThirdsHi), -t) + (s3Lo * twoThirdsHi + s3 * twoThirdsLo);
  const D z = s2, z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const auto a = [&](int k) { return c(2.0 / (2 * k + 5)); };  // the coefficient of z^k
  const D p01 = fmaLanes(z, a(1), a(0)), p23 = fmaLanes(z, a(3), a(2)), p45 = fmaLanes(z, a(5), a(4));
  const D p67 = fmaLanes(z, a(7), a(6)), p89 = fmaLanes(z, a(9), a(8));
  const D p03 = fmaLanes(z2, p23, p01), p47 = fmaLanes(z2, p67, p45), p810 = fmaLanes(z2, a(10), p89);
  const D tail = s3 * z * fmaLanes(z8, p810, fmaLanes(z4, p47, p03));
  // ln x = e ln2Hi + 2s + t + lo: the first sum is exact (ln2Hi has 32 bits, e 11); each sum of
  // two is split into its rounded value and its error (Fast2Sum: the first term is the larger
  // where it is not 0), and the errors go to lo with the small terms.
  const D a0 = e * ln2Hi, b0 = 2.0 * s;
  const D h1 = a0 + b0, l1 = b0 - (h1 - a0);
  const D hi = h1 + t, l2 = t - (hi - h1);
  const D lo = ((l1 + l2) + (tLo + tail)) + (2.0 * sLo + 2.0 * s2 * sLo + e * ln2Lo);
  // y = n ln x = yHi + yLo, renormalized (Fast2Sum) so that yHi is y rounded: k is taken from it.
  const D nHi = n * hi;
  const D nLo = fmaLanes(c(n), hi, -nHi) + n * lo;
  const D yHi = nHi + nLo, yLo = nLo - (yHi - nHi);
  // exp(y) = 2^k exp(r), r = y - k ln 2 = rHi + rLo; yHi - k ln2Hi is exact (Sterbenz).
  constexpr double yMin = -1022 * 0x1.62e42fefa39efp-1, yMax = 1023 * 0x1.62e42fefa39efp-1;
  const D clamped = choose(less(yHi, yMin), c(yMin), choose(greater(yHi, yMax), c(yMax), yHi));
  const D shifted = clamped * 0x1.71547652b82fep0 + roundingShift;  // y / ln 2, rounded
  const D k = shifted - roundingShift;
  const D ra = clamped - k * ln2Hi, rb = yLo - k * ln2Lo;
  const D r = ra + rb, rLo = (ra - r) + rb;
  // exp(r) - 1 = r + r^2 q(r), q(r) = 1/2 + r/6 + ... + r^11/13!.
  const D r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const auto g = [&](int j) {  // 1 / (j + 2)!, the factorial exact in double
    double factorial = 1;
    for (int i = 2; i <= j + 2; ++i) factorial *= i;
    return c(1.0 / factorial);
  };
  const D q01 = fmaLanes(r, g(1), g(0)), q23 = fmaLanes(r, g(3), g(2)), q45 = fmaLanes(r, g(5), g(4));
  const D q67 = fmaLanes(r, g(7), g(6)), q89 = fmaLanes(r, g(9), g(8)), q1011 = fmaLanes(r, g(11), g(10));
  const D q03 = fmaLanes(r2, q23, q01), q47 = fmaLanes(r2, q67, q45), q811 = fmaLanes(r2, q1011, q89);
  const D q = fmaLanes(r8, q811, fmaLanes(r4, q47, q03));
  const D expR = 1.0 + (r + fmaLanes(r2, q, rLo));
  // 2^k from its bits: the shifted sum's low bits are k.
  const U scale = ((U(shifted) - U(c(roundingShift))) + 1023u) << 52;
  return expR * D(scale);
}
inline Lanes<double> powLanes(Lanes<double> x, double n) {
  // A register at a time where the vector is split: through it, GCC 12 moves this long chain's
  // lanes through memory.
  using U4 = std::uint64_t __attribute__((vector_size(32)));
  using U8 = std::uint64_t __attribute__((vector_size(64)));
  if constexpr (kSplitLanes<Lanes<double>>)
    return byHalves(
        [n](Lanes<double, 4> half) { return powDoubles<Lanes<double, 4>, LaneMask<double, 4>, U4>(half, n); }, x);
  else
    return powDoubles<Lanes<double>, LaneMask<double>, U8>(x, n);
}

// Bit i set where lane i of a mask (or of any integer lanes) is not 0: one instruction where the
// target has it, so that finding a mask's lanes (std::countr_zero) is not a chain of lane
// extractions.
template <typename M>
unsigned laneBits(M mask) {
  constexpr int n = sizeof(M) / sizeof(mask[0]);
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (sizeof(M) == 32 && sizeof(mask[0]) == 4) {
    const __m256i v = __m256i(mask);
    return _mm256_test_epi32_mask(v, v);
  } else if constexpr (sizeof(M) == 32 && sizeof(mask[0]) == 8) {
    const __m256i v = __m256i(mask);
    return _mm256_test_epi64_mask(v, v);
  } else if constexpr (sizeof(M) == 64 && sizeof(mask[0]) == 8) {
    const __m512i v = __m512i(mask);
    return _mm512_test_epi64_mask(v, v);
  } else if constexpr (sizeof(M) == 64 && sizeof(mask[0]) == 4) {
    const __m512i v = __m512i(mask);
    return _mm512_test_epi32_mask(v, v);
  }
#elif defined(__AVX__)
  // A register's sign bits at a time: eight floats or four doubles are one register, eight
  // doubles two (kSplitLanes).
  if constexpr (sizeof(M) == 32 && sizeof(mask[0]) == 4)
    return unsigned(_mm256_movemask_ps(__m256(notEqual(mask, 0))));
  else if constexpr (sizeof(M) == 32 && sizeof(mask[0]) == 8)
    return unsigned(_mm256_movemask_pd(__m256d(notEqual(mask, 0))));
  else if constexpr (sizeof(M) == 64 && sizeof(mask[0]) == 8)
    return laneBits(lowHalf(mask)) | laneBits(highHalf(mask)) << 4;
#elif defined(__SSE2__)
  // The lanes' sign bits, four (or two) at a time: SSE2 is every x86-64 machine's.
  const auto set = notEqual(mask, 0);  // -1 where not 0
  if constexpr (n == 8 && sizeof(mask[0]) == 4) {
    return unsigned(_mm_movemask_ps(__m128(__builtin_shufflevector(set, set, 0, 1, 2, 3)))) |
           unsigned(_mm_movemask_ps(__m128(__builtin_shufflevector(set, set, 4, 5, 6, 7)))) << 4;
  } else if constexpr (n == 4 && sizeof(mask[0]) == 8) {
    return unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 0, 1)))) |
           unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 2, 3)))) << 2;
  } else if constexpr (n == 8 && sizeof(mask[0]) == 8) {
    return unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 0, 1)))) |
           unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 2, 3)))) << 2 |
           unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 4, 5)))) << 4 |
           unsigned(_mm_movemask_pd(__m128d(__builtin_shufflevector(set, set, 6, 7)))) << 6;
  }
#endif
  unsigned bits = 0;
  for (int i = 0; i < n; ++i) bits |= unsigned(mask[i] != 0) << i;
  return bits;
}
template <typename M>
bool anyLane(M mask) {
  return laneBits(mask) != 0;
}
// laneBits' inverse: the mask whose lane i is set where bit i of `bits` is.
template <typename T, int W = kLanes>
LaneMask<T, W> maskOfBits(unsigned bits) {
  static_assert(W == 8 || W == 4);
  constexpr LaneMask<T, W> bit = [] {
    if constexpr (W == 8)
      return LaneMask<T, W>{1, 2, 4, 8, 16, 32, 64, 128};
    else
      return LaneMask<T, W>{1, 2, 4, 8};
  }();
  return notEqual(bit & static_cast<std::remove_cvref_t<decltype(bit[0])>>(bits), 0);
}

// Writes eight RGBA pixels, interleaved, to 32-byte-aligned `out` (16 in a portable build), with
// non-temporal stores: a frame is written once and read by someone else, so its cache lines need
// not be read in first (a 1080p RGBA32F frame is 33 MB). Returns false where it wrote nothing
// (no SSE2, or `out` unaligned): the caller writes the pixels itself. Call streamFence() before
// another thread reads them.
inline bool streamPixels(float* out, Lanes<float> r, Lanes<float> g, Lanes<float> b, Lanes<float> a) {
#if defined(__AVX__)
  static_assert(kLanes == 8);
  if (reinterpret_cast<std::uintptr_t>(out) % 32 != 0) return false;
  // The 4 x 8 transpose: pixel i's R, G, B, A next to each other.
  const __m256 rg0 = _mm256_unpacklo_ps(__m256(r), __m256(g)), rg1 = _mm256_unpackhi_ps(__m256(r), __m256(g));
  const __m256 ba0 = _mm256_unpacklo_ps(__m256(b), __m256(a)), ba1 = _mm256_unpackhi_ps(__m256(b), __m256(a));
  const __m256 p04 = _mm256_shuffle_ps(rg0, ba0, 0x44), p15 = _mm256_shuffle_ps(rg0, ba0, 0xee);
  const __m256 p26 = _mm256_shuffle_ps(rg1, ba1, 0x44), p37 = _mm256_shuffle_ps(rg1, ba1, 0xee);
  _mm256_stream_ps(out, _mm256_permute2f128_ps(p04, p15, 0x20));
  _mm256_stream_ps(out + 8, _mm256_permute2f128_ps(p26, p37, 0x20));
  _mm256_stream_ps(out + 16, _mm256_permute2f128_ps(p04, p15, 0x31));
  _mm256_stream_ps(out + 24, _mm256_permute2f128_ps(p26, p37, 0x31));
  return true;
#elif defined(__SSE2__)
  // Portable builds: two 4 x 4 transposes and 16-byte stores, the same bytes.
  if (reinterpret_cast<std::uintptr_t>(out) % 16 != 0) return false;
  const auto half = [&](float* p, int h) {
    const auto quarter = [h](Lanes<float> v) {
      return h == 0 ? __m128(__builtin_shufflevector(v, v, 0, 1, 2, 3))
                    : __m128(__builtin_shufflevector(v, v, 4, 5, 6, 7));
    };
    __m128 p0 = quarter(r), p1 = quarter(g), p2 = quarter(b), p3 = quarter(a);
    _MM_TRANSPOSE4_PS(p0, p1, p2, p3);
    _mm_stream_ps(p, p0), _mm_stream_ps(p + 4, p1), _mm_stream_ps(p + 8, p2), _mm_stream_ps(p + 12, p3);
  };
  half(out, 0), half(out + 16, 1);
  return true;
#else
  (void)out, (void)r, (void)g, (void)b, (void)a;
  return false;
#endif
}
inline void streamFence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

// A 3-vector per lane, and glm's operations on it with glm's evaluation order.
template <typename T, int W = kLanes>
struct Vec3L {
  Lanes<T, W> x, y, z;
};
template <typename T, int W = kLanes>
Vec3L<T, W> splat(const glm::vec<3, T>& v) {
  return {broadcast<T, W>(v.x), broadcast<T, W>(v.y), broadcast<T, W>(v.z)};
}
// A 3-vector's halves, and the 3-vector of two halves (lowHalf, joinHalves above).
template <typename T, int W>
[[gnu::always_inline]] inline Vec3L<T, W / 2> lowHalf(const Vec3L<T, W>& v) {
  return {lowHalf(v.x), lowHalf(v.y), lowHalf(v.z)};
}
template <typename T, int W>
[[gnu::always_inline]] inline Vec3L<T, W / 2> highHalf(const Vec3L<T, W>& v) {
  return {highHalf(v.x), highHalf(v.y), highHalf(v.z)};
}
template <typename T, int W>
[[gnu::always_inline]] inline Vec3L<T, 2 * W> joinHalves(const Vec3L<T, W>& low, const Vec3L<T, W>& high) {
  return {joinHalves(low.x, high.x), joinHalves(low.y, high.y), joinHalves(low.z, high.z)};
}
template <typename T, int W>
const Lanes<T, W>& component(const Vec3L<T, W>& v, int k) {
  return k == 0 ? v.x : k == 1 ? v.y : v.z;
}
template <typename T, int W>
Lanes<T, W>& component(Vec3L<T, W>& v, int k) {
  return k == 0 ? v.x : k == 1 ? v.y : v.z;
}
template <typename T, int W>
Vec3L<T, W> operator+(const Vec3L<T, W>& a, const Vec3L<T, W>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename T, int W>
Vec3L<T, W> operator-(const Vec3L<T, W>& a, const Vec3L<T, W>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename T, int W>
Vec3L<T, W> operator-(const Vec3L<T, W>& a) {
  return {-a.x, -a.y, -a.z};
}
template <typename T, int W>
Vec3L<T, W> operator*(const Vec3L<T, W>& a, Lanes<T, W> s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <typename T, int W>
Vec3L<T, W> operator*(const Vec3L<T, W>& a, const glm::vec<3, T>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <typename T, int W>
Vec3L<T, W> operator/(const Vec3L<T, W>& a, Lanes<T, W> s) {
  return {a.x / s, a.y / s, a.z / s};
}
template <typename T, int W>
Lanes<T, W> dot(const Vec3L<T, W>& a, const Vec3L<T, W>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
// glm::cross.
template <typename T, int W>
Vec3L<T, W> cross(const Vec3L<T, W>& x, const Vec3L<T, W>& y) {
  return {x.y * y.z - y.y * x.z, x.z * y.x - y.z * x.x, x.x * y.y - y.x * x.y};
}
// glm::normalize: x · inversesqrt(dot(x, x)), with inversesqrt = 1 / sqrt.
template <typename T, int W>
Vec3L<T, W> normalize(const Vec3L<T, W>& v) {
  return v * (T(1) / sqrtLanes(dot(v, v)));
}
template <typename T, int W>
Vec3L<T, W> select(LaneMask<T, W> mask, const Vec3L<T, W>& a, const Vec3L<T, W>& b) {
  return {choose(mask, a.x, b.x), choose(mask, a.y, b.y), choose(mask, a.z, b.z)};
}
// glm's mat3 * vec3: column by column.
template <typename T, int W>
Vec3L<T, W> operator*(const glm::mat<3, 3, T>& m, const Vec3L<T, W>& v) {
  return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
          m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
}

// glm's mat4 * vec4(p, 1), its xyz: (m0 x + m1 y) + (m2 z + m3).
template <typename T, int W>
Vec3L<T, W> transformPoint(const glm::mat<4, 4, T>& m, const Vec3L<T, W>& p) {
  return {(m[0][0] * p.x + m[1][0] * p.y) + (m[2][0] * p.z + m[3][0]),
          (m[0][1] * p.x + m[1][1] * p.y) + (m[2][1] * p.z + m[3][1]),
          (m[0][2] * p.x + m[1][2] * p.y) + (m[2][2] * p.z + m[3][2])};
}

}  // namespace valo::scene
