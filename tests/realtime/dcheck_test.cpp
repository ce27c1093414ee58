// VALO_DCHECK (scene/check.hpp): in checked builds (Debug, the asan preset) a failed invariant
// aborts naming itself; elsewhere the condition is not even evaluated.
#include <gtest/gtest.h>

#include "realtime/fixed_point.hpp"
#include "scene/check.hpp"

namespace valo::realtime {
namespace {

TEST(Dcheck, EvaluatesItsConditionOnlyInCheckedBuilds) {
  int evaluated = 0;
  VALO_DCHECK(++evaluated == 1, "counted");
  EXPECT_EQ(evaluated, scene::kDchecks ? 1 : 0);
}

TEST(DcheckDeathTest, AFailedInvariantAbortsNamingItself) {
  if (!scene::kDchecks) GTEST_SKIP() << "VALO_DCHECKS is off in this build (on in the debug and asan presets)";
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the process may hold TBB's worker threads
  EXPECT_DEATH(VALO_DCHECK(1 + 1 == 3, "arithmetic"), R"(VALO_DCHECK\(1 \+ 1 == 3\) failed: arithmetic)");
  // A kernel's own check: an edge set up from a vertex beyond the guard band's fixed-point range.
  const FixedPoint far{kMaxFixed, 0}, near{0, 0};
  EXPECT_DEATH(Edge::between(far, near), "beyond the guard band");
  EXPECT_EQ(Edge::between({256, 0}, near).B, -256);
}

}  // namespace
}  // namespace valo::realtime
