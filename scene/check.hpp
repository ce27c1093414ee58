#pragma once
// VALO_DCHECK(condition, message): an invariant a hot path assumes rather than tests (inputs are
// validated at the boundary, CONTRIBUTING.md "Code style" 5). Checked where VALO_DCHECKS is
// defined: Debug builds and the asan preset, whose test runs then hold every kernel to its
// assumptions (CMakePresets.json). Elsewhere it compiles to nothing, and its condition is not
// evaluated. A failed check prints the file, line, condition and message, and aborts.
#include <cstdio>
#include <cstdlib>

namespace valo::scene {

[[noreturn]] inline void dcheckFailed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: VALO_DCHECK(%s) failed: %s\n", file, line, condition, message);
  std::abort();
}

#ifdef VALO_DCHECKS
inline constexpr bool kDchecks = true;
#define VALO_DCHECK(condition, message) \
  ((condition) ? void(0) : ::valo::scene::dcheckFailed(#condition, message, __FILE__, __LINE__))
#else
inline constexpr bool kDchecks = false;
#define VALO_DCHECK(condition, message) void(0)
#endif

}  // namespace valo::scene
