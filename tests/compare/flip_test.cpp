// FLIP against the values NVIDIA's reference implementation computes for the pairs in
// ../shared/flip (README there), and its behaviour on constructed pairs.
#include <cmath>

#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "compare/flip.hpp"
#include "scene/error.hpp"
#include "tests/compare/metrics_json.hpp"

namespace valo::compare {
namespace {

const std::string kFlipData = VALO_SHARED_FLIP;

struct Expected {
  const char* pair;
  std::optional<std::pair<double, double>> exposures;
  double mean, max;
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.pair; }

class FlipReferenceValues : public ::testing::TestWithParam<Expected> {};

TEST_P(FlipReferenceValues, MeanAndMaxMatchTheReferenceImplementation) {
  const Expected& e = GetParam();
  const bool hdr = e.pair[0] == 'h';
  const std::string ext = hdr ? ".exr" : ".png";
  const ComparedImage ref = loadComparedImage(kFlipData + "/" + e.pair + "_ref" + ext);
  const ComparedImage test = loadComparedImage(kFlipData + "/" + e.pair + "_test" + ext);
  ASSERT_EQ(ref.encoding, hdr ? Encoding::Linear : Encoding::Display);
  const ImagePair pair(ref, test);
  CompareOptions options;
  options.flipOptions.exposures = e.exposures;
  const Comparison c = compareImages(pair, options);
  EXPECT_EQ(c.flip->hdr, hdr);
  EXPECT_NEAR(c.metrics[int(Mask::All)].flip->mean, e.mean, 1e-3) << e.pair;
  EXPECT_NEAR(c.metrics[int(Mask::All)].flip->max, e.max, 1e-2) << e.pair;
}

INSTANTIATE_TEST_SUITE_P(SharedFlipPairs, FlipReferenceValues,
                         ::testing::Values(Expected{"p1", {}, 0.096780, 0.345652},
                                           Expected{"p2", {}, 0.081444, 0.302652}, Expected{"p3", {}, 0.0, 0.0},
                                           Expected{"p4", {}, 0.245091, 0.957461},
                                           Expected{"h1", std::pair{-2.0, 1.0}, 0.152060, 0.628350},
                                           Expected{"h2", std::pair{-2.0, 1.0}, 0.598751, 0.964508}),
                         [](const ::testing::TestParamInfo<Expected>& param) { return std::string(param.param.pair); });

TEST(Flip, AutomaticExposuresOfAFullyCoveredImageAreTheReferenceImplementations) {
  // h1 has no coverage channel: every pixel counts, as in the reference implementation.
  const ImagePair pair(loadComparedImage(kFlipData + "/h1_ref.exr"), loadComparedImage(kFlipData + "/h1_test.exr"));
  const FlipResult r = flip(pair, {});
  EXPECT_NEAR(r.startExposure, -1.4194, 1e-3);
  EXPECT_NEAR(r.stopExposure, 0.6080, 1e-3);
  EXPECT_EQ(r.exposureCount, 3);
  double mean = 0;
  for (float e : r.error) mean += e;
  EXPECT_NEAR(mean / double(r.error.size()), 0.149988, 1e-3);
}

scene::Image objectOnBlack(int w, int h, float value, float noise) {
  scene::Image img(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool covered = x >= 100 && x < 140 && y >= 100 && y < 140;
      for (int c = 0; c < 3; ++c)
        img.at(x, y, c) = covered ? value * (1.0f + noise * float(((x * 7 + y * 13 + c) % 11) - 5) / 5.0f) : 0.0f;
      img.at(x, y, 3) = covered ? 1.0f : 0.0f;
    }
  return img;
}

TEST(Flip, MostlyBlackHdrPairIsStillEvaluated) {
  // The object covers 2.4 % of the image: the reference's median luminance is 0, which collapses
  // the reference implementation's automatic range. valo takes it from the covered pixels.
  const ComparedImage ref{objectOnBlack(256, 256, 2.0f, 0.0f), Encoding::Linear, "ref"};
  const ComparedImage test{objectOnBlack(256, 256, 2.0f, 0.3f), Encoding::Linear, "test"};
  const ImagePair pair(ref, test);
  const Comparison c = compareImages(pair, {});
  EXPECT_TRUE(c.flip->hdr);
  EXPECT_NE(c.flip->exposureSource.find("covered"), std::string::npos) << c.flip->exposureSource;
  EXPECT_GT(c.metrics[int(Mask::All)].flip->mean, 1e-3);
  EXPECT_GT(c.metrics[int(Mask::Interior)].flip->mean, 0.01);
  const auto gate = evaluateGate(parseGate("flip.mean<1e-6"), throughJson(c.metrics));
  ASSERT_EQ(gate.size(), 1u);
  EXPECT_FALSE(gate[0].pass) << gate[0].reason;

  // Without coverage channels the statistics come from the pixels of non-zero luminance.
  scene::Image r3(256, 256, {"R", "G", "B"}), t3(256, 256, {"R", "G", "B"});
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      for (int ch = 0; ch < 3; ++ch)
        r3.at(x, y, ch) = ref.image.at(x, y, ch), t3.at(x, y, ch) = test.image.at(x, y, ch);
  const ImagePair noCoverage({r3, Encoding::Linear, "ref"}, {t3, Encoding::Linear, "test"});
  const FlipResult f = flip(noCoverage, {});
  EXPECT_NE(f.exposureSource.find("non-zero"), std::string::npos) << f.exposureSource;
  double mean = 0;
  for (float e : f.error) mean += e;
  EXPECT_GT(mean / double(f.error.size()), 1e-3);
}

TEST(Flip, IdenticalImagesGiveZeroAndAOnePixelChangeMovesTheMaxThere) {
  const ComparedImage a = loadComparedImage(kFlipData + "/p1_ref.png");
  ComparedImage b = a;
  const ImagePair same(a, b);
  const FlipResult zero = flip(same, {});
  EXPECT_EQ(*std::max_element(zero.error.begin(), zero.error.end()), 0.0f);

  const int x = 201, y = 77;
  for (int c = 0; c < 3; ++c) b.image.at(x, y, c) = 1.0f - b.image.at(x, y, c);
  const ImagePair changed(a, b);
  const FlipResult one = flip(changed, {});
  const auto at = std::size_t(std::max_element(one.error.begin(), one.error.end()) - one.error.begin());
  EXPECT_EQ(at, std::size_t(y) * a.image.width() + x);
  EXPECT_GT(one.error[at], 0.1f);
}

TEST(Flip, NonFiniteInputIsNaNInTheErrorMap) {
  ComparedImage a = loadComparedImage(kFlipData + "/h1_ref.exr");
  ComparedImage b = loadComparedImage(kFlipData + "/h1_test.exr");
  b.image.at(5, 6, 1) = std::numeric_limits<float>::quiet_NaN();
  const ImagePair pair(a, b);
  const FlipResult r = flip(pair, {});
  EXPECT_TRUE(std::isnan(r.error[std::size_t(6) * a.image.width() + 5]));
  EXPECT_FALSE(std::isnan(r.error[0]));
}

// The test image scaled by `factor`.
ComparedImage scaled(const ComparedImage& image, float factor) {
  ComparedImage s = image;
  for (int y = 0; y < s.image.height(); ++y)
    for (int x = 0; x < s.image.width(); ++x)
      for (int c = 0; c < 3; ++c) s.image.at(x, y, c) *= factor;
  return s;
}

TEST(Flip, AVeryBrightTestImageIsAsWrongAsAMerelyBrightOne) {
  // Tone-mapped, a test image 1e10 times the reference is white wherever the reference is lit:
  // ACES saturates (reaches 1) at about 12, and 1e10 squared is still a float. At 1e20 the
  // square overflows float and, unguarded, FLIP collapsed to ~1e-38 and passed flip.mean<0.05.
  // Both must give the same, large, error map.
  const ComparedImage ref{objectOnBlack(256, 256, 0.5f, 0.3f), Encoding::Linear, "ref"};
  const FlipResult bright = flip(ImagePair(ref, scaled(ref, 1e10f)), {});
  for (float factor : {1e20f, 1e30f, 3e38f}) {
    const FlipResult r = flip(ImagePair(ref, scaled(ref, factor)), {});
    ASSERT_EQ(r.error.size(), bright.error.size());
    std::size_t differ = 0;
    for (std::size_t p = 0; p < r.error.size(); ++p) differ += r.error[p] != bright.error[p];
    EXPECT_EQ(differ, 0u) << "x" << factor;
    const ComparedImage test = scaled(ref, factor);
    const ImagePair pair(ref, test);
    const Comparison c = compareImages(pair, {});
    EXPECT_GT(c.metrics[int(Mask::Interior)].flip->mean, 0.3) << "x" << factor;
    const auto gate = evaluateGate(parseGate("interior.flip.mean<0.05"), throughJson(c.metrics));
    EXPECT_FALSE(gate[0].pass) << "x" << factor << ": " << gate[0].reason;
  }
  // And the other way round: a reference that bright against a normal test.
  const FlipResult dark = flip(ImagePair(scaled(ref, 1e20f), ref), {});
  double mean = 0;
  for (float e : dark.error) mean += e;
  EXPECT_GT(mean / double(dark.error.size()), 0.01);
}

TEST(Flip, AnExposureRangeBeyondFloatsScalesIsAnErrorNotABlackImage) {
  // A reference lit at 2e-38 needs a scale of about 2^127 to reach the tone curve's
  // 0.85: as float it is inf, and both images would be tone-mapped white alike.
  const ComparedImage ref{objectOnBlack(256, 256, 2e-38f, 0.0f), Encoding::Linear, "ref"};
  const ComparedImage test{objectOnBlack(256, 256, 4e-38f, 0.0f), Encoding::Linear, "test"};
  try {
    flip(ImagePair(ref, test), {});
    FAIL() << "no error";
  } catch (const scene::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("beyond float's range of scales"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace valo::compare
