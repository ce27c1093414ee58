#include "valo/testing.hpp"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <ostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "compare/gate.hpp"
#include "compare/heatmap.hpp"
#include "compare/image_pair.hpp"
#include "scene/image_io.hpp"

namespace valo::testing {
namespace {

namespace fs = std::filesystem;

// Where a failing match leaves its images: $VALO_TEST_ARTIFACTS, else GoogleTest's temporary
// directory; one folder per failure, named for the running test.
fs::path artifactFolder() {
  const char* env = std::getenv("VALO_TEST_ARTIFACTS");
  const fs::path root = env && *env ? fs::path(env) : fs::path(::testing::TempDir());
  static std::atomic<int> failures{0};
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = test ? fmt::format("{}.{}", test->test_suite_name(), test->name()) : "valo";
  fs::path folder = root / fmt::format("{}-{}", name, failures++);
  fs::create_directories(folder);
  return folder;
}

class GateMatcher : public ::testing::MatcherInterface<const scene::Image&> {
 public:
  GateMatcher(scene::Image reference, std::string gate)
      : reference_(std::move(reference)), gate_(std::move(gate)), terms_(compare::parseGate(gate_)) {}

  bool MatchAndExplain(const scene::Image& test, ::testing::MatchResultListener* listener) const override {
    try {
      return judge(test, listener);
    } catch (const std::exception& e) {  // images that cannot be compared (another size): a failure that says why
      *listener << e.what();
      return false;
    }
  }

  void DescribeTo(std::ostream* os) const override { *os << "passes the gate " << gate_ << " against the reference"; }
  void DescribeNegationTo(std::ostream* os) const override {
    *os << "fails the gate " << gate_ << " against the reference";
  }

 private:
  bool judge(const scene::Image& test, ::testing::MatchResultListener* listener) const {
    const compare::ComparedImage a{reference_, compare::Encoding::Linear, "reference"},
        b{test, compare::Encoding::Linear, "test"};
    const compare::ImagePair pair(a, b);
    compare::CompareOptions options;
    options.thresholds = compare::overThresholds(terms_);
    const compare::Comparison c = compare::compareImages(pair, options);
    bool passed = true;
    for (const compare::GateResult& r : compare::evaluateGate(terms_, c.metrics))
      if (!r.pass) {
        *listener << (passed ? "" : "\n") << r.term << ": " << r.reason;
        passed = false;
      }
    if (passed) return true;
    const fs::path folder = artifactFolder();
    scene::writePng(reference_, folder / "reference.png");
    scene::writePng(test, folder / "test.png");
    scene::writePng(compare::heatmap(pair, {}), folder / "heatmap.png", scene::PngValues::Display);
    *listener << "\nimages: " << (folder / "reference.png").string() << ", " << (folder / "test.png").string() << ", "
              << (folder / "heatmap.png").string();
    return false;
  }

  scene::Image reference_;
  std::string gate_;
  std::vector<compare::GateTerm> terms_;
};

}  // namespace

::testing::Matcher<const scene::Image&> PassesGate(const scene::Image& reference, std::string gate) {
  return ::testing::MakeMatcher(new GateMatcher(reference, std::move(gate)));
}

::testing::Matcher<const scene::Image&> MatchesReference(const scene::Scene& scene, std::string gate) {
  return PassesGate(renderReference(scene), std::move(gate));
}

}  // namespace valo::testing

namespace valo::scene {

void PrintTo(const Image& image, std::ostream* os) {
  *os << image.width() << "x" << image.height() << " image (" << fmt::format("{}", fmt::join(image.channels(), " "))
      << ")";
}

}  // namespace valo::scene
