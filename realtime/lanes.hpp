#pragma once
// The rasterizer's SIMD lanes: kLanes pixels at once through the compiler's vector extensions
// (GCC, Clang), which map them onto the target's vector registers or split them where those are
// narrower. Every lane does the arithmetic a scalar float would, in the same order.

#include <cmath>
#include <cstdint>
#include <cstring>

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

inline F32x loadLanes(const float* p) {
  F32x v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void storeLanes(float* p, F32x v) { std::memcpy(p, &v, sizeof v); }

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

// A 3-vector per lane, and glm's operations on it with glm's evaluation order.
struct Vec3x {
  F32x x, y, z;
};
inline const F32x& component(const Vec3x& v, int k) { return k == 0 ? v.x : k == 1 ? v.y : v.z; }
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
