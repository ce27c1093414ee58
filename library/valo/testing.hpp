#pragma once
// GoogleTest matchers over valo's comparison and gates (docs/library.md):
//
//   EXPECT_THAT(frame, valo::testing::PassesGate(reference, "interior.max<2e-4,flip.mean<0.01"));
//   EXPECT_THAT(frame, valo::testing::MatchesReference(scene, "interior.rmse<1e-3"));
//
// On failure the message lists every failing term with its value, and the reference, the test
// frame and their error heatmap are written as PNG files under $VALO_TEST_ARTIFACTS (default:
// GoogleTest's temporary directory), their paths printed.
#include <ostream>
#include <string>

#include <gmock/gmock.h>

#include "valo/valo.hpp"

namespace valo::testing {

::testing::Matcher<const scene::Image&> PassesGate(const scene::Image& reference, std::string gate);

// The scene's exact reference is rendered once, when the matcher is made.
::testing::Matcher<const scene::Image&> MatchesReference(const scene::Scene& scene, std::string gate);

}  // namespace valo::testing

namespace valo::scene {
// How GoogleTest prints an image in a failure: its size and channels, not its bytes.
void PrintTo(const Image& image, std::ostream* os);
}  // namespace valo::scene
