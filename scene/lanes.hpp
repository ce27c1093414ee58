#pragma once
// SIMD lanes: kLanes values at once through the compiler's vector extensions (GCC, Clang), which
// map them onto the target's vector registers or split them where those are narrower. Eight
// floats (the rasterizer's pixels) or eight doubles (the reference's). Every lane does the
// arithmetic a scalar would, in the same order, so a lane's result is the scalar's.

#include <cmath>
#include <cstdint>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include <glm/glm.hpp>

// glibc's vector math library (libmvec) has pow and powf for 2 to 16 lanes; declaring them
// `simd` (OpenMP 4.0 §2.8.2, as glibc's own math-vector.h does under -ffast-math) lets the
// compiler call them from a vectorized loop. Without libmvec the loop calls the scalar function.
extern "C" {
#pragma omp declare simd notinbranch
float powf(float, float) noexcept;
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

template <typename V>
V sqrtLanes(V v) {
  V r{};
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = std::sqrt(v[i]);
  return r;
}

// x^n per lane (libmvec's where the compiler vectorizes the loop).
inline Lanes<float> powLanes(Lanes<float> x, float n) {
  Lanes<float> r{};
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = powf(x[i], n);
  return r;
}
inline Lanes<double> powLanes(Lanes<double> x, double n) {
  Lanes<double> r{};
#pragma omp simd
  for (int i = 0; i < kLanes; ++i) r[i] = pow(x[i], n);
  return r;
}

template <typename M>
bool anyLane(M mask) {
  bool any = false;
  for (int i = 0; i < kLanes; ++i) any = any || mask[i] != 0;
  return any;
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
  return {Lanes<T>{} + v.x, Lanes<T>{} + v.y, Lanes<T>{} + v.z};
}
template <typename T>
const Lanes<T>& component(const Vec3L<T>& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
template <typename T>
Lanes<T>& component(Vec3L<T>& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
template <typename T>
Vec3L<T> operator+(const Vec3L<T>& a, const Vec3L<T>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <typename T>
Vec3L<T> operator-(const Vec3L<T>& a, const Vec3L<T>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <typename T>
Vec3L<T> operator-(const Vec3L<T>& a) { return {-a.x, -a.y, -a.z}; }
template <typename T>
Vec3L<T> operator*(const Vec3L<T>& a, Lanes<T> s) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T>
Vec3L<T> operator*(const Vec3L<T>& a, const glm::vec<3, T>& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <typename T>
Vec3L<T> operator/(const Vec3L<T>& a, Lanes<T> s) { return {a.x / s, a.y / s, a.z / s}; }
template <typename T>
Lanes<T> dot(const Vec3L<T>& a, const Vec3L<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
// glm::normalize: x · inversesqrt(dot(x, x)), with inversesqrt = 1 / sqrt.
template <typename T>
Vec3L<T> normalize(const Vec3L<T>& v) { return v * (T(1) / sqrtLanes(dot(v, v))); }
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
