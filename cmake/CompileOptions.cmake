# Compile options as an INTERFACE target: every valo target links valo::options PRIVATE.
# Native: everything for the building machine's instruction set, the fastest valo there and the
# default where valo is the top-level project (the command line, its benchmarks). Portable (OFF,
# the package preset, and for a project that adds valo as a subdirectory): x86-64-v2, with the hot
# loops compiled again for x86-64-v3 and v4 and picked at run time (scene/isa.hpp); the same bits
# either way, and the cost of portability is in docs/performance.md, "Instruction sets".
option(VALO_NATIVE "Generate code for the building machine's instruction set (SIMD width)" ${PROJECT_IS_TOP_LEVEL})
# What a native build targets (GCC's -march): the building machine, or a named one, so that a fleet
# builds for its runners (znver3) and a wide machine can build, profile and run the code a
# narrower one would get (docs/performance.md, "Instruction sets").
set(VALO_ARCH "native" CACHE STRING "Target of a native build (-march): native, znver3, x86-64-v3, ...")
# A portable build's tuning (GCC's -mtune), the same for its baseline and its levels' loops
# (scene/isa.hpp): docs/performance.md, "Instruction sets", has what it was chosen by.
set(VALO_PORTABLE_TUNE "znver3" CACHE STRING "Tuning of a portable build (-mtune)")
set(VALO_ISA_LEVELS OFF)
if(NOT VALO_NATIVE AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(VALO_ISA_LEVELS ON)
endif()
option(VALO_DCHECKS "Check the hot paths' invariants (VALO_DCHECK, scene/check.hpp) in any build type" OFF)

add_library(valo_options INTERFACE)
add_library(valo::options ALIAS valo_options)
target_compile_options(valo_options INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion>
  # No fused multiply-add contraction: results stay bit-identical across machines, with or
  # without FMA units, and equal to the written arithmetic.
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>
  # valo never reads errno: without it sqrt needs no error branch, and loops over it vectorize.
  # Results are unchanged.
  $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>
  # GCC and Clang note that vector arguments change ABI across target attributes: they never
  # cross a library's interface (scene/isa.hpp's runAt takes a callable).
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-psabi>
  # Clang notes each `omp simd` loop over a vector's lanes (scene/lanes.hpp) that it does not
  # vectorize as a loop; the result is the same either way.
  $<$<CXX_COMPILER_ID:Clang>:-Wno-pass-failed>
  $<$<AND:$<BOOL:${VALO_NATIVE}>,$<CXX_COMPILER_ID:GNU,Clang>>:-march=${VALO_ARCH}>)
# GCC moves a vector wider than the target's registers (eight doubles where they are 32 bytes,
# scene/lanes.hpp's kSplitLanes) 16 bytes at a time under its znver tunings, and the code reads it
# back 32 bytes at a time: a failed store-to-load forwarding each. A native AVX2 build moves and
# stores 32 bytes at a time (GCC 12's -mmove-max, -mstore-max); docs/performance.md, "AVX2".
if(VALO_NATIVE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckCXXSourceCompiles)
  string(MAKE_C_IDENTIFIER "VALO_SPLIT_VECTORS_${VALO_ARCH}" split_check)
  set(CMAKE_REQUIRED_FLAGS "-march=${VALO_ARCH} -mmove-max=256 -mstore-max=256")
  check_cxx_source_compiles("
    #if !defined(__AVX2__) || defined(__AVX512F__)
    #error not a target whose vectors are 32 bytes
    #endif
    int main() {}" ${split_check})
  unset(CMAKE_REQUIRED_FLAGS)
  if(${split_check})
    target_compile_options(valo_options INTERFACE -mmove-max=256 -mstore-max=256)
  endif()
endif()
if(VALO_ISA_LEVELS)
  target_compile_options(valo_options INTERFACE -march=x86-64-v2 -mtune=${VALO_PORTABLE_TUNE})
  target_compile_definitions(valo_options INTERFACE VALO_ISA_LEVELS VALO_TUNE="${VALO_PORTABLE_TUNE}")
endif()
# The hot paths' invariant checks: in Debug builds, and where asked for (the asan preset).
target_compile_definitions(valo_options INTERFACE $<$<OR:$<CONFIG:Debug>,$<BOOL:${VALO_DCHECKS}>>:VALO_DCHECKS>)
