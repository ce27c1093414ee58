#pragma once
// The rasterizer's SIMD lanes (scene/lanes.hpp): kLanes pixels at once in float, and the
// non-temporal stores of its frame.

#include <cstdint>

#if defined(__AVX__)
#include <immintrin.h>
#endif

#include "scene/lighting_lanes.hpp"

namespace valo::realtime {

using scene::kLanes;
using F32x = scene::Lanes<float>;
using I32x = scene::LaneMask<float>;
using I64x = std::int64_t __attribute__((vector_size(8 * kLanes)));
using Vec3x = scene::Vec3L<float>;
using TermsX = scene::TermsL<float>;
using LaneMaterial = scene::LaneMaterial<float>;
using scene::anyLane;
using scene::normalize;
using scene::select;
using scene::shadeLanes;
using scene::splat;

inline constexpr I64x kLaneIndex64 = {0, 1, 2, 3, 4, 5, 6, 7};
inline constexpr F32x kLaneIndexF = {0, 1, 2, 3, 4, 5, 6, 7};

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

}  // namespace valo::realtime
