#pragma once
// The rasterizer's SIMD lanes (scene/lanes.hpp): kLanes pixels at once in float.

#include <cstdint>

#include "scene/lighting_lanes.hpp"

namespace valo::realtime {

using scene::kLanes;
using F32x = scene::Lanes<float>;
using I32x = scene::LaneMask<float>;
using I64x = std::int64_t __attribute__((vector_size(8 * kLanes)));  // edge functions of long edges
using Vec3x = scene::Vec3L<float>;
using TermsX = scene::TermsL<float>;
using LaneMaterial = scene::LaneMaterial<float>;
using scene::anyLane;
using scene::broadcast;
using scene::laneBits;
using scene::normalize;
using scene::select;
using scene::shadeLanes;
using scene::splat;
using scene::streamFence;
using scene::streamPixels;

inline constexpr I32x kLaneIndex = {0, 1, 2, 3, 4, 5, 6, 7};
inline constexpr F32x kLaneIndexF = {0, 1, 2, 3, 4, 5, 6, 7};

// A span's lanes in the per-pixel stage: W pixels of a row, kLanes or, where the loops have
// AVX-512's registers (scene::registerBytes), sixteen.
template <int W>
using Floats = scene::Lanes<float, W>;
template <int W>
using Ints = scene::LaneMask<float, W>;
template <int W>
using Vec3s = scene::Vec3L<float, W>;
template <int W>
using TermsOf = scene::TermsL<float, W>;
template <int W>
inline constexpr Ints<W> kLaneIndexOf = [] {
  if constexpr (W == kLanes)
    return kLaneIndex;
  else
    return Ints<16>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
}();
template <int W>
inline constexpr Floats<W> kLaneIndexFOf = __builtin_convertvector(kLaneIndexOf<W>, Floats<W>);

}  // namespace valo::realtime
