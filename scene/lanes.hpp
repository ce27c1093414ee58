#pragma once
// SIMD lanes: kLanes values at once through the compiler's vector extensions (GCC, Clang), which
// map them onto the target's vector registers or split them where those are narrower. Eight
// floats (the rasterizer's pixels) or eight doubles (the reference's). Every lane does the
// arithmetic a scalar would, in the same order, so a lane's result is the scalar's.

#include <cmath>
#include <cstdint>
#include <type_traits>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include <glm/glm.hpp>

// glibc's vector math library (libmvec) has pow for 2 to 8 lanes; declaring it `simd` (OpenMP
// 4.0 §2.8.2, as glibc's own math-vector.h does under -ffast-math) lets the compiler call it from
// a vectorized loop. Without libmvec the loop calls the scalar pow.
extern "C" {
#pragma omp declare simd notinbranch
double pow(double, double) noexcept;
}

namespace valo::scene {

inline constexpr int kLanes = 8;

template <typename T>
struct LaneTypes;
template <>
struct LaneTypes<float> {
  using Value = float __attribute__((vector_size(4 * kLanes)));
  using Mask = std::int32_t __attribute__((vector_size(4 * kLanes)));  // -1 (true) or 0 per lane
};
template <>
struct LaneTypes<double> {
  using Value = double __attribute__((vector_size(8 * kLanes)));
  using Mask = std::int64_t __attribute__((vector_size(8 * kLanes)));
};
template <typename T>
using Lanes = typename LaneTypes<T>::Value;
template <typename T>
using LaneMask = typename LaneTypes<T>::Mask;

// Every lane v: `v − 0` is v exactly, also for −0 (`0 + v` is not, so the compiler must add).
template <typename T>
Lanes<T> broadcast(T v) {
  return v - Lanes<T>{};
}

template <typename V>
V sqrtLanes(V v) {
  V r{};
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = std::sqrt(v[i]);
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
#endif
#if defined(__AVX512F__)
    if constexpr (sizeof(V) == 64 && sizeof(a[0]) == 8) return V(_mm512_fmadd_pd(__m512d(a), __m512d(b), __m512d(c)));
#endif
    V r{};
#pragma omp simd
    for (int i = 0; i < kLanes; ++i) r[i] = std::fma(a[i], b[i], c[i]);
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
inline Lanes<float> powLanes(Lanes<float> x, float n) {
  using F = Lanes<float>;
  using I = LaneMask<float>;
  const auto c = [](float v) { return broadcast(v); };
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

// x^n per lane in double: libmvec's pow where the compiler vectorizes the loop. simdlen asks for
// its kLanes-wide variant where the target has one (AVX-512), which GCC would otherwise call
// twice at half width (docs/performance.md, "reference/").
inline Lanes<double> powLanes(Lanes<double> x, double n) {
  Lanes<double> r{};
#pragma omp simd simdlen(kLanes)
  for (int i = 0; i < kLanes; ++i) r[i] = pow(x[i], n);
  return r;
}

// Bit i set where lane i of a mask (or of any integer lanes) is not 0: one instruction where the
// target has it, so that finding a mask's lanes (std::countr_zero) is not a chain of lane
// extractions.
template <typename M>
unsigned laneBits(M mask) {
  static_assert(kLanes == 8);
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (sizeof(M) == 32 && sizeof(mask[0]) == 4) {
    const __m256i v = __m256i(mask);
    return _mm256_test_epi32_mask(v, v);
  } else if constexpr (sizeof(M) == 64 && sizeof(mask[0]) == 8) {
    const __m512i v = __m512i(mask);
    return _mm512_test_epi64_mask(v, v);
  }
#endif
  unsigned bits = 0;
  for (int i = 0; i < kLanes; ++i) bits |= unsigned(mask[i] != 0) << i;
  return bits;
}
template <typename M>
bool anyLane(M mask) {
  return laneBits(mask) != 0;
}
// laneBits' inverse: the mask whose lane i is set where bit i of `bits` is.
template <typename T>
LaneMask<T> maskOfBits(unsigned bits) {
  static_assert(kLanes == 8);
  constexpr LaneMask<T> bit = {1, 2, 4, 8, 16, 32, 64, 128};
  return (bit & static_cast<std::remove_cvref_t<decltype(bit[0])>>(bits)) != 0;
}

// Writes eight RGBA pixels, interleaved, to 32-byte-aligned `out`, with non-temporal stores where
// the target has AVX: a frame is written once and read by someone else, so its cache lines need
// not be read in first (a 1080p RGBA32F frame is 33 MB). Returns false where it wrote nothing
// (no AVX, or `out` unaligned): the caller writes the pixels itself. Call streamFence() before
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
#else
  (void)out, (void)r, (void)g, (void)b, (void)a;
  return false;
#endif
}
inline void streamFence() {
#if defined(__AVX__)
  _mm_sfence();
#endif
}

// A 3-vector per lane, and glm's operations on it with glm's evaluation order.
template <typename T>
struct Vec3L {
  Lanes<T> x, y, z;
};
template <typename T>
Vec3L<T> splat(const glm::vec<3, T>& v) {
  return {broadcast(v.x), broadcast(v.y), broadcast(v.z)};
}
template <typename T>
const Lanes<T>& component(const Vec3L<T>& v, int k) {
  return k == 0 ? v.x : k == 1 ? v.y : v.z;
}
template <typename T>
Lanes<T>& component(Vec3L<T>& v, int k) {
  return k == 0 ? v.x : k == 1 ? v.y : v.z;
}
template <typename T>
Vec3L<T> operator+(const Vec3L<T>& a, const Vec3L<T>& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <typename T>
Vec3L<T> operator-(const Vec3L<T>& a, const Vec3L<T>& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <typename T>
Vec3L<T> operator-(const Vec3L<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <typename T>
Vec3L<T> operator*(const Vec3L<T>& a, Lanes<T> s) {
  return {a.x * s, a.y * s, a.z * s};
}
template <typename T>
Vec3L<T> operator*(const Vec3L<T>& a, const glm::vec<3, T>& b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
template <typename T>
Vec3L<T> operator/(const Vec3L<T>& a, Lanes<T> s) {
  return {a.x / s, a.y / s, a.z / s};
}
template <typename T>
Lanes<T> dot(const Vec3L<T>& a, const Vec3L<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
// glm::cross.
template <typename T>
Vec3L<T> cross(const Vec3L<T>& x, const Vec3L<T>& y) {
  return {x.y * y.z - y.y * x.z, x.z * y.x - y.z * x.x, x.x * y.y - y.x * x.y};
}
// glm::normalize: x · inversesqrt(dot(x, x)), with inversesqrt = 1 / sqrt.
template <typename T>
Vec3L<T> normalize(const Vec3L<T>& v) {
  return v * (T(1) / sqrtLanes(dot(v, v)));
}
template <typename T>
Vec3L<T> select(LaneMask<T> mask, const Vec3L<T>& a, const Vec3L<T>& b) {
  return {mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z};
}
// glm's mat3 * vec3: column by column.
template <typename T>
Vec3L<T> operator*(const glm::mat<3, 3, T>& m, const Vec3L<T>& v) {
  return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z, m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
          m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
}

// glm's mat4 * vec4(p, 1), its xyz: (m0 x + m1 y) + (m2 z + m3).
template <typename T>
Vec3L<T> transformPoint(const glm::mat<4, 4, T>& m, const Vec3L<T>& p) {
  return {(m[0][0] * p.x + m[1][0] * p.y) + (m[2][0] * p.z + m[3][0]),
          (m[0][1] * p.x + m[1][1] * p.y) + (m[2][1] * p.z + m[3][1]),
          (m[0][2] * p.x + m[1][2] * p.y) + (m[2][2] * p.z + m[3][2])};
}

}  // namespace valo::scene
