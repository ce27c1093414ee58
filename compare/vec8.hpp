#pragma once
// Eight lanes of float and of double for compare/'s kernels, through GCC's vector extensions
// (one source for every instruction set), with the few operations GCC lowers badly written out.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <tbb/parallel_for.h>

#include "scene/isa.hpp"

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace valo::compare {

using F8 = float __attribute__((vector_size(32)));
using F16 = float __attribute__((vector_size(64)));
using I8 = std::int32_t __attribute__((vector_size(32)));
using D8 = double __attribute__((vector_size(64)));
using D4 = double __attribute__((vector_size(32)));

// A vector of any width from (or to) p, which need not be aligned.
template <class V, class T>
V loadLanes(const T* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class V, class T>
void storeLanes(T* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
// Eight lanes.
inline F8 load8(const float* p) { return loadLanes<F8>(p); }
inline D8 load8(const double* p) { return loadLanes<D8>(p); }
template <class V, class T>
void store8(T* p, V v) {
  static_assert(sizeof(V) == 8 * sizeof(T));
  storeLanes(p, v);
}

// body.template operator()<V>(i) for every i in [0, n), in parallel, compiled for the level the
// kernels run at (scene::kernelIsa) with V its register: Narrow (32 bytes) or Wide (64).
template <class Narrow, class Wide, class Body>
void parallelForInRegisters(std::size_t n, const Body& body) {
  static_assert(sizeof(Narrow) == 32 && sizeof(Wide) == 64);
  const scene::Isa isa = scene::kernelIsa();
  const auto run = [&]<class V>() {
    const auto at = [&](std::size_t i) { body.template operator()<V>(i); };
    tbb::parallel_for(std::size_t(0), n, scene::atIsa(isa, at));
  };
  if (scene::registerBytes(isa) == 64)
    run.template operator()<Wide>();
  else
    run.template operator()<Narrow>();
}

// Float lanes widened to double, exactly. GCC 12 lowers __builtin_convertvector here to two
// 4-lane conversions and a lane insert; AVX-512 has one instruction for it (vcvtps2pd zmm). The
// zero-masking form with every lane selected is that instruction, without the unmasked form's
// undefined source operand (a -Wmaybe-uninitialized warning in GCC 12).
inline D8 widen(F8 v) {
#if defined(__AVX512F__)
  return D8(_mm512_maskz_cvtps_pd(__mmask8(0xff), __m256(v)));
#else
  return __builtin_convertvector(v, D8);
#endif
}

// Bit l set where lane l of a comparison's result is true (-1).
inline unsigned laneMask(I8 comparison) {
#if defined(__AVX2__)
  return unsigned(_mm256_movemask_ps(__m256(comparison)));
#elif defined(__SSE2__)
  // Portable builds: the sign bits four lanes at a time (SSE2 is every x86-64 machine's).
  return unsigned(_mm_movemask_ps(__m128(__builtin_shufflevector(comparison, comparison, 0, 1, 2, 3)))) |
         unsigned(_mm_movemask_ps(__m128(__builtin_shufflevector(comparison, comparison, 4, 5, 6, 7)))) << 4;
#else
  unsigned mask = 0;
  for (int l = 0; l < 8; ++l) mask |= unsigned(comparison[l] != 0) << l;
  return mask;
#endif
}

// table[index[l]] in lane l.
inline I8 gather8(const std::int32_t* table, I8 index) {
#if defined(__AVX2__)
  return I8(_mm256_i32gather_epi32(table, __m256i(index), 4));
#else
  I8 v;
  for (int l = 0; l < 8; ++l) v[l] = table[index[l]];
  return v;
#endif
}

}  // namespace valo::compare
