// The tolerance models beyond thresholds (compare/local_error.hpp, compare/position_deviation.hpp,
// ranged and warn: gate terms, ignored pixels) on constructed images whose answer is known, and
// against a brute-force evaluation of each definition on random images.
#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "compare/error_histogram.hpp"
#include "scene/error.hpp"
#include "tests/compare/metrics_json.hpp"

namespace valo::compare {
namespace {

// A w × h RGBA image: colour(x, y) for R, G, B, fully covered.
template <class Colour>
ComparedImage image(int w, int h, Colour colour) {
  scene::Image img(w, h, {"R", "G", "B", "A"});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::array<float, 3> c = colour(x, y);
      for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
      img.at(x, y, 3) = 1;
    }
  return {img, Encoding::Linear, "constructed"};
}

std::array<float, 3> grey(float v) { return {v, v, v}; }

Comparison compared(const ImagePair& pair, const std::string& gate) {
  CompareOptions options;
  options.flip = false;
  requestFor(parseGate(gate), options);
  return compareImages(pair, options);
}

double value(const ImagePair& pair, const std::string& term) {
  const Comparison c = compared(pair, term + "<1e30");
  const auto v = gateValue(parseGate(term + "<1e30")[0], throughJson(c.metrics));
  EXPECT_TRUE(v) << term;
  return v.value_or(std::nan(""));
}

TEST(LocalError, AConcentratedDefectIsNotAveragedAway) {
  // 64 × 64, zero error but for a 4 × 4 block of |Δ| = 0.5 in R, G and B at (40, 10).
  const auto ref = image(64, 64, [](int, int) { return grey(0.25f); });
  const auto test =
      image(64, 64, [](int x, int y) { return grey(x >= 40 && x < 44 && y >= 10 && y < 14 ? 0.75f : 0.25f); });
  const ImagePair pair(ref, test);
  EXPECT_NEAR(value(pair, "mae"), 0.5 * 16 / 4096, 1e-12) << "the global mean dilutes it 256 times";
  EXPECT_NEAR(value(pair, "local(4)"), 0.5, 1e-12) << "a 4 × 4 window over the block holds all of it";
  EXPECT_NEAR(value(pair, "local(8)"), 0.5 * 16 / 64, 1e-12) << "an 8 × 8 window holds it in a quarter";
  EXPECT_NEAR(value(pair, "local(1)"), 0.5, 1e-12);
  const Comparison c = compared(pair, "local(4)<1");
  const LocalError& l = c.metrics[int(Mask::All)].channels[kPooled].local.at(0);
  EXPECT_EQ(l.x, 40);
  EXPECT_EQ(l.y, 10);
  // One channel alone: R's error is the block's too; and a window larger than the image.
  EXPECT_NEAR(value(pair, "r.local(2)"), 0.5, 1e-12);
  EXPECT_NEAR(value(pair, "local(100)"), 0.5 * 16 / 10000, 1e-12) << "N² divides even past the image's size";
}

TEST(LocalError, EqualsABruteForceWindowSearchOnRandomImages) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int w = 37, h = 23;
  std::vector<float> a(std::size_t(w) * h * 3), b(a.size());
  for (float& v : a) v = u(rng);
  for (float& v : b) v = u(rng) < 0.7f ? 0.0f : u(rng);
  const auto at = [&](const std::vector<float>& v, int x, int y, int c) { return v[(std::size_t(y) * w + x) * 3 + c]; };
  const auto ref = image(w, h, [&](int x, int y) {
    return std::array{at(a, x, y, 0), at(a, x, y, 1), at(a, x, y, 2)};
  });
  const auto test = image(w, h, [&](int x, int y) {
    return std::array{at(a, x, y, 0) + at(b, x, y, 0), at(a, x, y, 1) - at(b, x, y, 1), at(a, x, y, 2)};
  });
  const ImagePair pair(ref, test);
  for (int n : {1, 2, 5, 16, 23}) {
    double worst = 0;
    for (int y0 = 0; y0 + n <= h; ++y0)
      for (int x0 = 0; x0 + n <= w; ++x0) {
        double sum = 0;
        for (int y = y0; y < y0 + n; ++y)
          for (int x = x0; x < x0 + n; ++x)
            for (Channel c : {Channel::R, Channel::G, Channel::B})
              sum +=
                  std::fabs(pair.plane(true, c)[std::size_t(y) * w + x] - pair.plane(false, c)[std::size_t(y) * w + x]);
        worst = std::max(worst, sum / 3 / (double(n) * n));
      }
    EXPECT_NEAR(value(pair, fmt::format("local({})", n)), worst, 1e-12 * std::max(1.0, worst)) << "N = " << n;
  }
}

// A vertical edge: white from column `edge` on, black before it; a thin line where `line` ≥ 0.
ComparedImage edgeImage(int edge, int line = -1) {
  return image(32, 16, [=](int x, int) { return grey(x == line ? 0.5f : x >= edge ? 1.0f : 0.0f); });
}

TEST(PositionDeviation, AnEdgeOnePixelAwayPassesWithinRadiusOne) {
  const ImagePair pair(edgeImage(12), edgeImage(13));
  EXPECT_EQ(value(pair, "over(0.1).count"), 16) << "one column of 16 pixels differs";
  EXPECT_EQ(value(pair, "shift(0,0.1).count"), 16) << "radius 0 is the plain threshold";
  EXPECT_EQ(value(pair, "shift(1,0.1).count"), 0) << "each pixel of the column has a match one pixel away";
  // Three pixels away: columns 12 to 14 differ. Within 1, column 12's reference white has no
  // white test pixel, 13's has none either way and 14's black test pixel no black reference
  // one; within 2, columns 12 and 14 still fail; within 3 every pixel has its match.
  const ImagePair far(edgeImage(12), edgeImage(15));
  EXPECT_EQ(value(far, "shift(1,0.1).count"), 48);
  EXPECT_EQ(value(far, "shift(2,0.1).count"), 32);
  EXPECT_EQ(value(far, "shift(3,0.1).count"), 0);
  EXPECT_NEAR(value(far, "shift(1,0.1).fraction"), 48.0 / 512, 1e-15);
}

TEST(PositionDeviation, AMissingThinLineFailsWhereAOneWaySearchPassesIt) {
  // The reference has a grey line at column 5 on black; the test left it out. Every test pixel
  // (black) has a black reference neighbour, so dEQP's one-way search passes the whole image.
  const ImagePair pair(edgeImage(20, 5), edgeImage(20));
  EXPECT_EQ(value(pair, "shift(1,0.1).count"), 16) << "the line's 16 reference pixels have no match in the test";
  // The same defect the other way round: a line the reference does not have.
  const ImagePair extra(edgeImage(20), edgeImage(20, 5));
  EXPECT_EQ(value(extra, "shift(1,0.1).count"), 16);
}

TEST(PositionDeviation, EqualsTheDefinitionOnRandomImages) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> level(0, 3);
  const int w = 19, h = 13;
  std::vector<int> a(std::size_t(w) * h), b(a.size());
  for (int& v : a) v = level(rng);
  for (int& v : b) v = level(rng);
  const auto ref = image(w, h, [&](int x, int y) { return grey(0.3f * float(a[std::size_t(y) * w + x])); });
  const auto test = image(w, h, [&](int x, int y) { return grey(0.3f * float(b[std::size_t(y) * w + x])); });
  const ImagePair pair(ref, test);
  for (int radius : {0, 1, 2}) {
    // By the definition: a pixel fails when either image's value there has no equal within R in the other.
    const auto found = [&](const std::vector<int>& in, int v, int x, int y) {
      for (int qy = std::max(0, y - radius); qy <= std::min(h - 1, y + radius); ++qy)
        for (int qx = std::max(0, x - radius); qx <= std::min(w - 1, x + radius); ++qx)
          if (in[std::size_t(qy) * w + qx] == v) return true;
      return false;
    };
    int failing = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = std::size_t(y) * w + x;
        failing += !found(a, b[p], x, y) || !found(b, a[p], x, y);
      }
    EXPECT_EQ(value(pair, fmt::format("shift({},0.1).count", radius)), failing) << "R = " << radius;
  }
}

TEST(PositionDeviation, NaNMatchesNothingAndFailsTheGate) {
  auto test = edgeImage(12);
  test.image.at(3, 3, 1) = std::nanf("");
  const ImagePair pair(edgeImage(12), test);
  EXPECT_EQ(value(pair, "shift(2,0.1).count"), 1);
  const auto r = evaluateGate(parseGate("shift(2,0.1).count<5"), compared(pair, "shift(2,0.1).count<5").metrics);
  EXPECT_FALSE(r[0].pass) << "a non-finite pixel fails every term of its mask";
}

TEST(IgnoredPixels, AreInNoMaskAndNoMetric) {
  const auto ref = image(64, 64, [](int, int) { return grey(0.25f); });
  const auto test =
      image(64, 64, [](int x, int y) { return grey(x >= 40 && x < 44 && y >= 10 && y < 14 ? 0.75f : 0.25f); });
  ImagePair pair(ref, test);
  std::vector<std::uint8_t> ignored(64 * 64, 0);
  for (int y = 8; y < 16; ++y)
    for (int x = 38; x < 46; ++x) ignored[std::size_t(y) * 64 + x] = 1;
  pair.ignore(ignored);
  EXPECT_EQ(pair.ignoredPixels(), 64u);
  CompareOptions options;
  requestFor(parseGate("local(4)<1,shift(1,0.1).count<1"), options);
  const Comparison c = compareImages(pair, options);
  const MaskMetrics& all = c.metrics[int(Mask::All)];
  EXPECT_EQ(all.pixels, 4096u - 64u);
  EXPECT_EQ(c.metrics[int(Mask::Interior)].pixels, 4096u - 64u);
  EXPECT_EQ(all.channels[kPooled].max, 0.0) << "the defect is inside the ignored region";
  EXPECT_EQ(all.channels[kPooled].local.at(0).mean, 0.0);
  EXPECT_EQ(all.shift.at(0).pixels, 0u);
  EXPECT_EQ(all.shift.at(0).fraction, 0.0);
  EXPECT_EQ(all.ssim.pixels, c.metrics[int(Mask::Interior)].ssim.pixels);
  EXPECT_LT(all.ssim.pixels, 4096u - 64u) << "SSIM's windows need a border, and the region is left out";
  // FLIP's filters spread the defect past the region: its statistics are those of the pixels left.
  float flipMax = 0;
  for (std::size_t p = 0; p < pair.pixels(); ++p)
    if (!ignored[p]) flipMax = std::max(flipMax, c.flip->error[p]);
  EXPECT_EQ(all.flip->max, flipMax);
  const ErrorHistogram h = errorHistogram(pair, Mask::All);
  EXPECT_EQ(h.zero, 4096u - 64u);
  EXPECT_THROW(pair.ignore(std::vector<std::uint8_t>(5)), std::invalid_argument);
}

TEST(RangedGate, PastTheBetterEndIsAnUnexpectedPass) {
  Metrics m;
  m[int(Mask::Interior)].channels[kPooled].rmse = 2e-6;
  m[int(Mask::All)].channels[kPooled].psnr = 70;
  const auto r = evaluateGate(parseGate("1e-5<=interior.rmse<1e-4,interior.rmse<1e-4,40<=psnr<60,60>psnr>=40"), m);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].outcome, GateOutcome::UnexpectedPass);
  EXPECT_FALSE(r[0].pass) << "an unexpected pass fails, so the budget gets tightened";
  EXPECT_NE(r[0].reason.find("tightened"), std::string::npos) << r[0].reason;
  EXPECT_TRUE(r[1].pass);
  // PSNR grows as images agree: its budget is the lower end, whichever way the range is written.
  EXPECT_EQ(r[2].outcome, GateOutcome::UnexpectedPass);
  EXPECT_EQ(r[3].outcome, GateOutcome::UnexpectedPass);
  m[int(Mask::All)].channels[kPooled].psnr = 30;
  m[int(Mask::Interior)].channels[kPooled].rmse = 5e-5;
  const auto again = evaluateGate(parseGate("1e-5<=interior.rmse<1e-4,40<=psnr<60"), m);
  EXPECT_EQ(again[0].outcome, GateOutcome::Pass);
  EXPECT_EQ(again[1].outcome, GateOutcome::Fail);
  EXPECT_NE(again[1].reason.find(">= 40"), std::string::npos) << again[1].reason;
}

TEST(WarnGate, ReportsWithoutFailingExceptForNaN) {
  Metrics m;
  m[int(Mask::All)].channels[kPooled].max = 0.5;
  const auto r = evaluateGate(parseGate("warn:max<0.1,warn:1e-3<max<1,warn:rmse<1"), m);
  EXPECT_TRUE(r[0].pass);
  EXPECT_TRUE(r[0].warning());
  EXPECT_EQ(r[0].outcome, GateOutcome::Fail);
  EXPECT_FALSE(r[1].warning()) << "within its range";
  EXPECT_FALSE(r[2].warning());
  m[int(Mask::All)].channels[kPooled].max = std::nan("");
  EXPECT_FALSE(evaluateGate(parseGate("warn:max<0.1"), m)[0].pass) << "NaN never passes, warn: or not";
  m[int(Mask::All)].channels[kPooled].max = 0;
  m[int(Mask::All)].nonfinitePixels = 1;
  EXPECT_FALSE(evaluateGate(parseGate("warn:max<0.1"), m)[0].pass);
  EXPECT_FALSE(evaluateGate(parseGate("warn:local(4)<0.1"), Metrics{})[0].pass) << "a value not computed";
  // Through results' JSON: outcome and warn survive.
  const auto doc = scene::JsonDocument::parse(toJson(r).dump(), "gates.json");
  const auto back = readGateResults(doc->root());
  EXPECT_TRUE(back[0].warning());
  EXPECT_EQ(back[0].outcome, GateOutcome::Fail);
}

TEST(Gate, NewTermsAreParsedAndTheirTyposNamed) {
  const auto terms = parseGate("warn:interior.g.local(8)<1e-3, silhouette.shift(1,0.02).count<=3 ,1<max<2");
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_TRUE(terms[0].warn);
  EXPECT_EQ(terms[0].mask, Mask::Interior);
  EXPECT_EQ(terms[0].channel, int(Channel::G));
  EXPECT_EQ(terms[0].size, 8);
  EXPECT_EQ(terms[1].metric, GateMetric::Shift);
  EXPECT_EQ(terms[1].statistic, GateStatistic::Count);
  EXPECT_EQ(terms[1].size, 1);
  EXPECT_EQ(terms[1].threshold, 0.02);
  EXPECT_EQ(terms[2].op, GateOp::Less);
  EXPECT_EQ(terms[2].bound, 2);
  EXPECT_EQ(*terms[2].tighterOp, GateOp::Greater);
  EXPECT_EQ(terms[2].tighterBound, 1);
  const std::pair<const char*, const char*> bad[] = {
      {"local(0)<1", "window size N from 1"},
      {"local(2.5)<1", "window size N from 1"},
      {"local<1", "local(N)"},
      {"shift(9,0.1).count<1", "radius R from 0 to 8"},
      {"shift(1).count<1", "shift(R,T)"},
      {"r.shift(1,0.1)<1", "computed on the image"},
      {"2<max<1", "holds no value"},
      {"1<max>2", "point the same way"},
      {"1<max<2<3", "at most two"},
      {"local(4).max<1", "unknown statistic"},
  };
  for (const auto& [term, message] : bad) {
    try {
      parseGate(term);
      ADD_FAILURE() << term << " was accepted";
    } catch (const scene::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << term << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(term), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace valo::compare
