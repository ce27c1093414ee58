// valo::testing's matchers and the facade's gate, on images whose answer is known by construction:
// a flat grey frame and the same frame with one pixel's red raised by exactly 0.25 (representable
// in float), so the largest difference is 0.25 and every other metric's value follows from it.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "valo/testing.hpp"
#include "valo/valo.hpp"

namespace {

namespace fs = std::filesystem;

valo::scene::Image grey() {
  valo::scene::Image image(32, 24);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      for (int c = 0; c < 3; ++c) image.at(x, y, c) = 0.5f;
      image.at(x, y, 3) = 1.0f;
    }
  return image;
}

valo::scene::Image oneRedderPixel() {
  valo::scene::Image image = grey();
  image.at(10, 12, 0) += 0.25f;
  return image;
}

TEST(Testing, APassingGateMatches) {
  EXPECT_THAT(oneRedderPixel(), valo::testing::PassesGate(grey(), "all.max<0.3,all.max>0.2"));
}

TEST(Testing, AFailingMatcherNamesEachFailingTermWithItsValueAndWritesItsImages) {
  const fs::path artifacts = fs::path(::testing::TempDir()) / "valo-testing-artifacts";
  fs::remove_all(artifacts);
  ASSERT_EQ(setenv("VALO_TEST_ARTIFACTS", artifacts.c_str(), 1), 0);
  const ::testing::Matcher<const valo::scene::Image&> m =
      valo::testing::PassesGate(grey(), "all.max<0.1,all.max>0.2,all.r.max<0.2");
  ::testing::StringMatchResultListener listener;
  EXPECT_FALSE(m.MatchAndExplain(oneRedderPixel(), &listener));
  unsetenv("VALO_TEST_ARTIFACTS");
  const std::string text = listener.str();
  EXPECT_NE(text.find("all.max<0.1: 0.25 is not < 0.1"), std::string::npos) << text;
  EXPECT_NE(text.find("all.r.max<0.2: 0.25 is not < 0.2"), std::string::npos) << text;
  EXPECT_EQ(text.find("all.max>0.2"), std::string::npos) << "a passing term is not a failure: " << text;
  // The message ends "images: A, B, C".
  const auto list = text.rfind("images: ");
  ASSERT_NE(list, std::string::npos) << text;
  const std::size_t last = text.find_last_not_of(" \n") + 1;
  std::vector<std::string> paths;
  for (std::size_t at = list + 8; at < last;) {
    const std::size_t end = std::min(text.find(", ", at), last);
    paths.push_back(text.substr(at, end - at));
    at = end + 2;
  }
  ASSERT_EQ(paths.size(), 3u) << text;
  for (int i = 0; i < 3; ++i) {
    const fs::path file = paths[std::size_t(i)];
    EXPECT_EQ(file.parent_path().parent_path(), artifacts) << file;
    EXPECT_TRUE(fs::is_regular_file(file) && fs::file_size(file) > 0) << file;
  }
  EXPECT_EQ(fs::path(paths[2]).filename(), "heatmap.png");
}

TEST(Testing, ImagesOfAnotherSizeFailSayingWhy) {
  ::testing::StringMatchResultListener listener;
  EXPECT_FALSE(valo::testing::PassesGate(grey(), "all.max<1").MatchAndExplain(valo::scene::Image(8, 8), &listener));
  EXPECT_NE(listener.str().find("32x24"), std::string::npos) << listener.str();
}

TEST(Testing, AFailureDescribesTheImageNotItsBytes) {
  EXPECT_EQ(::testing::PrintToString(grey()), "32x24 image (R G B A)");
}

TEST(Testing, TheFacadeGateListsFailuresWithValues) {
  const valo::GateResult r =
      valo::evaluateGate(valo::compareImages(grey(), oneRedderPixel()), "all.max<0.1,all.mae<1,flip.mean<2");
  EXPECT_FALSE(r.passed);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0], "all.max<0.1: 0.25 is not < 0.1");
  EXPECT_THROW(valo::evaluateGate(valo::compareImages(grey(), grey()), "all.nosuch<1"), valo::InputError);
}

}  // namespace
