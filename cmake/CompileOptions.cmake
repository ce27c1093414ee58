# Compile options as an INTERFACE target: every valo target links valo::options PRIVATE.
option(VALO_NATIVE "Generate code for the building machine's instruction set (SIMD width)" ON)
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
  # valo is built where it runs (README); the rasterizer's vector lanes need the machine's SIMD.
  $<$<AND:$<BOOL:${VALO_NATIVE}>,$<CXX_COMPILER_ID:GNU,Clang>>:-march=native>)
# The hot paths' invariant checks: in Debug builds, and where asked for (the asan preset).
target_compile_definitions(valo_options INTERFACE $<$<OR:$<CONFIG:Debug>,$<BOOL:${VALO_DCHECKS}>>:VALO_DCHECKS>)
