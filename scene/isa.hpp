#pragma once
// Instruction-set levels: which x86-64 micro-architecture level (x86-64 psABI, "Micro-Architecture
// Levels") valo's hot loops run at. A portable build (VALO_NATIVE=OFF, which defines
// VALO_ISA_LEVELS on x86-64) compiles everything for x86-64-v2 and each hot loop again for v3
// (AVX2, FMA) and v4 (AVX-512); runAt picks one at run time. A native build (VALO_NATIVE=ON)
// compiles for the building machine only, and runAt just calls.
//
// Every level computes the same bits: the arithmetic is written out (no contraction,
// cmake/CompileOptions.cmake), fused multiply-adds only where the code says so (std::fma, exact on
// every machine), and no vector math library whose variants differ (scene/lanes.hpp's pow).
// tests/library/isa_identity_test.cpp compares the bytes.

#include <optional>
#include <string>
#include <vector>

#include "scene/enum_names.hpp"

namespace valo::scene {

enum class Isa {
  Native,     // the native build's one level: whatever the compiler targeted
  X86_64_V2,  // SSE4.2, POPCNT
  X86_64_V3,  // AVX2, FMA, BMI2
  X86_64_V4,  // AVX-512 F, BW, CD, DQ, VL
};

inline constexpr EnumNames<Isa, 4> kIsaNames{{
    {Isa::Native, "native"},
    {Isa::X86_64_V2, "x86-64-v2"},
    {Isa::X86_64_V3, "x86-64-v3"},
    {Isa::X86_64_V4, "x86-64-v4"},
}};

// The levels this build can run on this machine, lowest first: {Native} in a native build.
std::vector<Isa> runnableIsas();

// The level the hot loops run at: the highest runnable, at most the cap that setMaxIsa gave, or
// else the environment's VALO_MAX_ISA (a level's name). Throws InputError naming VALO_MAX_ISA
// where it is not a level's name. Renderers read it once, when they are made.
Isa kernelIsa();
// Caps kernelIsa for the whole process (nullopt: no cap but VALO_MAX_ISA's); for tests and for
// reproducing another machine's run.
void setMaxIsa(std::optional<Isa> cap);

// "x86-64-v3 (AVX2, FMA; portable build, runnable here: x86-64-v2, x86-64-v3)": what explain prints.
std::string isaDescription(Isa isa);

// One register of lanes for the loops that run at `isa`: 64 bytes where they have AVX-512, else
// 32. A portable build's x86-64-v4 loops have AVX-512's registers although the build's target has
// not. GCC 12 keeps a vector the target must split in two on the stack through a loop (LDR-FLIP
// was 4x slower on AVX2 with 16 floats, SSIM's vertical sums spilled their accumulators with 8
// doubles). Kernels whose width changes no result, each lane's arithmetic being its own, take
// their width as a template parameter and pick it by this. kWideRegisters: whether a build
// compiles the large kernels' 64-byte forms (the rasterizer's per-pixel stage), only a native
// build for a target with AVX-512. A portable build does not: its x86-64-v4 loops ran them slower
// than eight lanes (GCC compares sixteen lanes one at a time there), and its AddressSanitizer
// build spent 32 minutes of CPU on the rasterizer (docs/performance.md).
#if defined(__AVX512F__)
inline constexpr int kRegisterBytes = 64;  // the build's target
#else
inline constexpr int kRegisterBytes = 32;
#endif
inline constexpr bool kWideRegisters = kRegisterBytes == 64;
inline int registerBytes(Isa isa) {
  return isa == Isa::X86_64_V4 || (isa == Isa::Native && kRegisterBytes == 64) ? 64 : 32;
}

namespace detail {
// `f` compiled for a level. flatten inlines everything f calls that the compiler can see, so the
// whole loop body is compiled for that level, not only its outermost call. The level's tuning is
// the build's (VALO_TUNE, cmake/CompileOptions.cmake): an arch= target otherwise resets it to
// GCC's generic tuning (which splits unaligned 256-bit loads in two), and a tune= that differs
// from the build's keeps GCC from inlining anything into the loop.
#if defined(VALO_ISA_LEVELS)
template <typename F>
[[gnu::target("arch=x86-64-v3,tune=" VALO_TUNE), gnu::flatten]] void runV3(F& f) {
  f();
}
template <typename F>
#if defined(__clang__)
[[gnu::target("arch=x86-64-v4,tune=" VALO_TUNE), gnu::flatten]]
#else
// GCC prefers 256-bit vectors on AVX-512 machines unless told otherwise (-mprefer-vector-width):
// valo's eight-double lanes are one 512-bit register.
[[gnu::target("arch=x86-64-v4,tune=" VALO_TUNE ",prefer-vector-width=512"), gnu::flatten]]
#endif
void runV4(F& f) {
  f();
}
#endif
}  // namespace detail

// Calls f(), compiled for `isa`. Call it inside a parallel loop's body, around the work of one
// task (a tile, a band, a block of vertices): what it calls is what is compiled for the level.
template <typename F>
void runAt(Isa isa, F&& f) {
#if defined(VALO_ISA_LEVELS)
  switch (isa) {
    case Isa::X86_64_V3:
      return detail::runV3(f);
    case Isa::X86_64_V4:
      return detail::runV4(f);
    default:
      break;
  }
#endif
  (void)isa;
  f();
}

// A parallel loop's body compiled for `isa`: tbb::parallel_for(0, n, atIsa(isa, [&](int i) { ... })).
template <typename F>
auto atIsa(Isa isa, F f) {
  return [isa, f](auto&&... args) { runAt(isa, [&] { f(args...); }); };
}

}  // namespace valo::scene
