#pragma once
// The rasterizer's SIMD lanes: kLanes pixels at once through the compiler's vector extensions
// (GCC, Clang), which map them onto the target's vector registers or split them where those are
// narrower. Every lane does the arithmetic a scalar float would, in the same order.

#include <cmath>
#include <cstdint>

#if defined(__AVX__)
#include <immintrin.h>
#endif

// glibc's vector math library (libmvec) has powf for 4, 8 and 16 lanes; declaring powf `simd`
// (OpenMP 4.0 §2.8.2, as glibc's own math-vector.h does under -ffast-math) lets the compiler call
// it from a vectorized loop. Without libmvec the loop calls the scalar powf.
extern "C" {
#pragma omp declare simd notinbranch
float powf(float, float) noexcept;
}

namespace valo::realtime {

inline constexpr int kLanes = 8;

using I64x = std::int64_t __attribute__((vector_size(8 * kLanes)));
using I32x = std::int32_t __attribute__((vector_size(4 * kLanes)));
using F32x = float __attribute__((vector_size(4 * kLanes)));

inline constexpr I64x kLaneIndex64 = {0, 1, 2, 3, 4, 5, 6, 7};
inline constexpr F32x kLaneIndexF = {0, 1, 2, 3, 4, 5, 6, 7};

inline F32x sqrtLanes(F32x v) {
  F32x r;
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = std::sqrt(v[i]);
  return r;
}

// x^n per lane (libmvec's powf where the compiler vectorizes the loop).
inline F32x powLanes(F32x x, float n) {
  F32x r;
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = powf(x[i], n);
  return r;
}

inline bool anyLane(I32x mask) {
  bool any = false;
  for (int i = 0; i < kLanes; ++i) any = any || mask[i] != 0;
  return any;
}

// Writes eight RGBA pixels, interleaved, to 32-byte-aligned `out`, with non-temporal stores where
// the target has AVX: a frame is written once and read by someone else, so its cache lines need
// not be read in first (a 1080p RGBA32F frame is 33 MB). Returns false where it wrote nothing
// (no AVX, or `out` unaligned): the caller writes the pixels itself. Call streamFence() before
// another thread reads them.
inline bool streamPixels(float* out, F32x r, F32x g, F32x b, F32x a) {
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
struct Vec3x {
  F32x x, y, z;
};
inline const F32x& component(const Vec3x& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
inline F32x& component(Vec3x& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
inline Vec3x operator+(const Vec3x& a, const Vec3x& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline Vec3x operator-(const Vec3x& a, const Vec3x& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3x operator*(const Vec3x& a, F32x s) { return {a.x * s, a.y * s, a.z * s}; }
inline Vec3x operator/(const Vec3x& a, F32x s) { return {a.x / s, a.y / s, a.z / s}; }
inline F32x dot(const Vec3x& a, const Vec3x& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// glm::normalize: x · inversesqrt(dot(x, x)), with inversesqrt = 1 / sqrt.
inline Vec3x normalize(const Vec3x& v) { return v * (1.0f / sqrtLanes(dot(v, v))); }
inline Vec3x select(I32x mask, const Vec3x& a, const Vec3x& b) {
  return {mask ? a.x : b.x, mask ? a.y : b.y, mask ? a.z : b.z};
}

}  // namespace valo::realtime
