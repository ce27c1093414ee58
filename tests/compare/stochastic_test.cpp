// compare/bias_test.hpp: Student's t against its closed forms (1, 2 and 4 degrees of freedom,
// and the normal limit), the per-pixel test against the statistic written out in the test, and
// frames of known noise with and without a bias.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "compare/bias_test.hpp"
#include "scene/error.hpp"

namespace valo::compare {
namespace {

TEST(StudentT, TwoSidedPValuesEqualTheClosedForms) {
  for (double t : {0.0, 0.1, 0.5, 1.0, 1.414, 2.0, 3.5, 10.0, 100.0}) {
    // 1 degree of freedom: the Cauchy distribution.
    EXPECT_NEAR(studentTwoSided(t, 1), 1 - 2 / std::numbers::pi * std::atan(t), 1e-12) << t;
    EXPECT_NEAR(studentTwoSided(t, 2), 1 - t / std::sqrt(t * t + 2), 1e-12) << t;
    EXPECT_NEAR(studentTwoSided(t, 4), 1 - t * (t * t + 6) / std::pow(t * t + 4, 1.5), 1e-12) << t;
    EXPECT_NEAR(studentTwoSided(-t, 4), studentTwoSided(t, 4), 1e-15) << "symmetric";
    // Many degrees of freedom: the normal distribution, within O(1/dof).
    EXPECT_NEAR(studentTwoSided(t, 1e7), std::erfc(t / std::sqrt(2.0)), 1e-6) << t;
  }
  EXPECT_NEAR(studentTwoSided(2.228, 10), 0.05, 1e-4) << "the textbook table's 5% point for 10 dof";
  EXPECT_EQ(studentTwoSided(std::nan(""), 4), 0.0);
  EXPECT_EQ(studentTwoSided(INFINITY, 4), 0.0);
}

// A w × h RGB image of `value` everywhere.
ComparedImage grey(int w, int h, float value) {
  scene::Image img(w, h, {"R", "G", "B"});
  for (float& v : img.pixels()) v = value;
  return {img, Encoding::Linear, "constructed"};
}

TEST(BiasTest, OnePixelsStatisticIsTheOneSampleT) {
  // Frames 1..5 at a pixel whose reference is 2: mean 3, sample variance 2.5, t = 1 / √(2.5 / 5).
  std::vector<ComparedImage> frames;
  for (int k = 1; k <= 5; ++k) frames.push_back(grey(1, 1, float(k)));
  const BiasStats s = biasTest(grey(1, 1, 2), frames, 0.05);
  const double t = 1 / std::sqrt(2.5 / 5);
  EXPECT_NEAR(s.minP, 1 - t * (t * t + 6) / std::pow(t * t + 4, 1.5), 1e-12);
  EXPECT_EQ(s.tests, 3u);
  EXPECT_NEAR(s.threshold, 1 - std::pow(0.95, 1.0 / 3), 1e-15) << "Šidák over the three channels";
  EXPECT_EQ(s.rejected, 0u) << "p ≈ 0.23";
}

TEST(BiasTest, UnbiasedNoisePassesAndABiasedBlockIsFound) {
  const int w = 64, h = 64, n = 32;
  std::mt19937 rng(2020);
  std::normal_distribution<float> noise(0.0f, 0.05f);
  const auto frames = [&](float bias) {
    std::vector<ComparedImage> out;
    for (int k = 0; k < n; ++k) {
      ComparedImage f = grey(w, h, 0.5f);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int c = 0; c < 3; ++c)
            f.image.at(x, y, c) += noise(rng) + (x >= 40 && x < 48 && y >= 8 && y < 16 ? bias : 0.0f);
      out.push_back(std::move(f));
    }
    return out;
  };
  const ComparedImage reference = grey(w, h, 0.5f);
  const BiasStats unbiased = biasTest(reference, frames(0.0f), 0.01);
  EXPECT_EQ(unbiased.rejected, 0u) << "min p " << unbiased.minP << " against " << unbiased.threshold;
  EXPECT_GT(unbiased.minP, unbiased.threshold);
  // A bias of twice the noise's σ in an 8 × 8 block: t ≈ 0.1 / (0.05 / √32) ≈ 11.
  const BiasStats biased = biasTest(reference, frames(0.1f), 0.01);
  EXPECT_EQ(biased.pixels, 64u);
  EXPECT_EQ(biased.rejected, 3u * 64u);
  EXPECT_GE(biased.minX, 40);
  EXPECT_LT(biased.minX, 48);
  EXPECT_NEAR(biased.fraction, 64.0 / (w * h), 1e-15);
  // The block left out (an ignore region): not tested, and not in the fraction's denominator.
  std::vector<std::uint8_t> leftOut(std::size_t(w) * h, 0);
  for (int y = 8; y < 16; ++y)
    for (int x = 40; x < 48; ++x) leftOut[std::size_t(y) * w + std::size_t(x)] = 1;
  const BiasStats without = biasTest(reference, frames(0.1f), 0.01, leftOut);
  EXPECT_EQ(without.tests, 3u * (w * h - 64u));
  EXPECT_EQ(without.rejected, 0u) << "min p " << without.minP << " at " << without.minX << "," << without.minY;
  EXPECT_GT(without.threshold, biased.threshold) << "Šidák's correction over fewer tests";
  // Nothing tested is no evidence: a fraction no gate passes.
  const BiasStats none = biasTest(reference, frames(0.1f), 0.01, std::vector<std::uint8_t>(std::size_t(w) * h, 1));
  EXPECT_EQ(none.tests, 0u);
  EXPECT_TRUE(std::isnan(none.fraction));
}

TEST(BiasTest, ConstantAndNonFiniteFrames) {
  const std::vector<ComparedImage> same = {grey(2, 2, 0.5f), grey(2, 2, 0.5f)};
  EXPECT_EQ(biasTest(grey(2, 2, 0.5f), same, 0.01).rejected, 0u) << "frames equal to the reference";
  EXPECT_EQ(biasTest(grey(2, 2, 0.4f), same, 0.01).pixels, 4u) << "a constant other value is certainly biased";
  std::vector<ComparedImage> nan = same;
  nan[1].image.at(1, 0, 2) = std::nanf("");
  EXPECT_EQ(biasTest(grey(2, 2, 0.5f), nan, 0.01).pixels, 1u) << "NaN never passes";
  EXPECT_THROW(biasTest(grey(2, 2, 0.5f), {grey(2, 2, 0.5f)}, 0.01), scene::InputError) << "one frame";
  EXPECT_THROW(biasTest(grey(2, 2, 0.5f), {grey(2, 2, 0.5f), grey(3, 2, 0.5f)}, 0.01), scene::InputError)
      << "sizes differ";
}

}  // namespace
}  // namespace valo::compare
