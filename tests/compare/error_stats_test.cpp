// compare/'s error statistics against independent computations: OpenImageIO's
// ImageBufAlgo::compare (MAE, RMSE, max and its pixel, PSNR) and a sort-based nearest-rank
// percentile over the same |Δ| values.
#include <algorithm>
#include <cmath>
#include <random>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "compare/error_stats.hpp"
#include "tests/compare/metrics_json.hpp"

namespace valo::compare {
namespace {

constexpr int kW = 203, kH = 117;  // odd sizes: partial SIMD blocks and row blocks

ComparedImage image(const std::vector<float>& rgba, std::vector<std::string> channels = {"R", "G", "B", "A"}) {
  scene::Image img(kW, kH, std::move(channels));
  img.pixels().assign(rgba.begin(), rgba.end());
  return {img, Encoding::Linear, "generated"};
}

struct Pair {
  ComparedImage ref, test;
};

// Generated pairs: random, gradients, HDR up to 100, partly equal, and differences from 0 and
// subnormal through 30 decades (kind 4); NaN/Inf are planted apart; a coverage pattern.
Pair generate(int kind, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> a(std::size_t(kW) * kH * 4), b(a.size());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const std::size_t p = (std::size_t(y) * kW + x) * 4;
      for (int c = 0; c < 3; ++c) {
        float r = 0, t = 0;
        switch (kind) {
          case 0:
            r = u(rng), t = u(rng);
            break;
          case 1:
            r = float(x) / kW * float(c + 1) / 3, t = r + 0.01f * float(y) / kH;
            break;
          case 2:
            r = 100.0f * u(rng) * u(rng), t = r * (1.0f + 0.1f * (u(rng) - 0.5f));
            break;
          case 3:
            r = u(rng), t = u(rng) < 0.3f ? r : r + 0.05f * u(rng);
            break;
          default: {
            const float pick = u(rng);
            if (pick < 0.2f)
              r = t = u(rng);
            else if (pick < 0.4f)
              r = 0, t = float(1 + int(u(rng) * 1000)) * std::numeric_limits<float>::denorm_min();
            else
              r = u(rng), t = r + std::pow(10.0f, -30.0f * u(rng));
          }
        }
        a[p + c] = r, b[p + c] = t;
      }
      // Coverage: a disc in the reference, a shifted disc in the test.
      a[p + 3] = std::hypot(x - 100.0, y - 58.0) < 40 ? 1.0f : 0.0f;
      b[p + 3] = std::hypot(x - 103.0, y - 58.0) < 40 ? 1.0f : 0.0f;
    }
  return {image(a), image(b)};
}

void plantNonFinite(Pair& pair, bool both) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  auto& a = pair.ref.image.pixels();
  auto& b = pair.test.image.pixels();
  b[(std::size_t(10) * kW + 20) * 4 + 1] = nan;
  a[(std::size_t(50) * kW + 70) * 4 + 0] = inf;
  if (both) a[(std::size_t(10) * kW + 20) * 4 + 1] = nan;
}

// The generated pair of `kind` as compared, with NaN and Inf planted in kinds 3 and 4.
ImagePair generatedPair(int kind, unsigned seed) {
  Pair pair = generate(kind, seed);
  if (kind >= 3) plantNonFinite(pair, false);
  return ImagePair(pair.ref, pair.test);
}

OIIO::ImageBuf toBuf(const scene::Image& img) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(img.width(), img.height(), img.channelCount(), OIIO::TypeDesc::FLOAT));
  buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, img.pixels().data());
  return buf;
}

void expectRelative(double ours, double theirs, double tolerance, const std::string& what) {
  if (std::isinf(theirs)) {
    EXPECT_EQ(ours, theirs) << what;
    return;
  }
  EXPECT_NEAR(ours, theirs, tolerance * std::max(std::fabs(theirs), 1e-300))
      << what << ": ours " << ours << ", OIIO " << theirs;
}

class ErrorStatsAgainstOiio : public ::testing::TestWithParam<int> {};

TEST_P(ErrorStatsAgainstOiio, MaeRmseMaxPsnrPerChannelEqualImageBufAlgoCompare) {
  const int kind = GetParam();
  Pair pair = generate(kind % 4, 17u + unsigned(kind));
  if (kind >= 4) plantNonFinite(pair, false);
  const ImagePair p(pair.ref, pair.test);
  const MaskedStats stats = errorStats(p, {0.01});
  const OIIO::ImageBuf a = toBuf(pair.ref.image), b = toBuf(pair.test.image);
  for (int c = 0; c < 3; ++c) {
    OIIO::ROI roi = a.roi();
    roi.chbegin = c, roi.chend = c + 1;
    const auto oiio = OIIO::ImageBufAlgo::compare(a, b, 1e-3f, 1e-3f, roi);
    const ErrorStats& e = stats[int(Mask::All)][c];
    const std::string what = "kind " + std::to_string(kind) + " channel " + std::to_string(c);
    expectRelative(e.mae, oiio.meanerror, 1e-9, what + " MAE");
    expectRelative(e.rmse, oiio.rms_error, 1e-9, what + " RMSE");
    expectRelative(e.psnr, oiio.PSNR, 1e-9, what + " PSNR");
    expectRelative(e.max, oiio.maxerror, 1e-9, what + " max");
    if (std::isfinite(oiio.maxerror)) {
      EXPECT_EQ(e.maxX, oiio.maxx) << what;
      EXPECT_EQ(e.maxY, oiio.maxy) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(GeneratedPairs, ErrorStatsAgainstOiio, ::testing::Range(0, 8));

TEST(ErrorStats, NanInBothImagesIsNotAMatch) {
  // OpenImageIO counts NaN against NaN as agreement; valo reports the pair as non-finite and
  // its max as +Inf, so no gate can pass it.
  Pair pair = generate(0, 5);
  plantNonFinite(pair, true);
  const ImagePair p(pair.ref, pair.test);
  const MaskedStats stats = errorStats(p, {0.01});
  EXPECT_TRUE(std::isinf(stats[int(Mask::All)][1].max));
  EXPECT_EQ(stats[int(Mask::All)][1].nonfinite, 1u);
  EXPECT_EQ(stats[int(Mask::All)][kPooled].nonfinitePixels, 2u);
}

// Nearest rank: the smallest value with at least p % of the values at or below it.
float sortedPercentile(std::vector<float> v, double p) {
  std::sort(v.begin(), v.end());
  const auto rank = std::size_t(std::ceil(p / 100.0 * double(v.size()))) - 1;
  return v[rank];
}

TEST(ErrorStats, PercentilesEqualSortBasedReferencePerMaskAndChannel) {
  for (int kind = 0; kind < 5; ++kind) {
    const ImagePair p = generatedPair(kind, 99u + unsigned(kind));
    const MaskedStats stats = errorStats(p, {0.01});
    for (Mask mask : kMasks)
      for (int c = 0; c < kStatChannels; ++c) {
        std::vector<float> values;
        for (std::size_t i = 0; i < p.pixels(); ++i) {
          if (mask != Mask::All && p.masks()[i] != mask) continue;
          for (int ch = 0; ch < kChannels; ++ch) {
            if (c == kPooled ? ch == 3 : ch != c) continue;
            const float r = p.plane(false, Channel(ch))[i], t = p.plane(true, Channel(ch))[i];
            if (std::isfinite(r) && std::isfinite(t)) values.push_back(std::fabs(t - r));
          }
        }
        if (values.empty()) continue;
        for (std::size_t k = 0; k < kPercentiles.size(); ++k)
          EXPECT_EQ(stats[int(mask)][c].percentiles[k], sortedPercentile(values, kPercentiles[k]))
              << "kind " << kind << " mask " << maskName(mask) << " channel " << statChannelName(c) << " p"
              << kPercentiles[k];
      }
  }
}

TEST(ErrorStats, MasksComeFromCoverageAndCountsAddUp) {
  const Pair pair = generate(0, 3);
  const ImagePair p(pair.ref, pair.test);
  std::array<std::size_t, 3> count{};
  for (std::size_t i = 0; i < p.pixels(); ++i) {
    const bool a = pair.ref.image.pixels()[i * 4 + 3] > 0, b = pair.test.image.pixels()[i * 4 + 3] > 0;
    ++count[a && b ? 0 : a || b ? 1 : 2];
  }
  const MaskedStats stats = errorStats(p, {0.01});
  EXPECT_EQ(stats[int(Mask::Interior)][0].pixels, count[0]);
  EXPECT_EQ(stats[int(Mask::Silhouette)][0].pixels, count[1]);
  EXPECT_EQ(stats[int(Mask::Background)][0].pixels, count[2]);
  EXPECT_EQ(stats[int(Mask::All)][kPooled].pixels, p.pixels());
}

TEST(ErrorStats, OverThresholdCountsPixelsAboveIt) {
  const Pair pair = generate(3, 8);
  const ImagePair p(pair.ref, pair.test);
  const MaskedStats stats = errorStats(p, {0.02});
  std::size_t over = 0, overG = 0;
  for (std::size_t i = 0; i < p.pixels(); ++i) {
    bool any = false;
    for (int c = 0; c < 3; ++c) {
      const bool o = std::fabs(p.plane(true, Channel(c))[i] - p.plane(false, Channel(c))[i]) > 0.02f;
      any = any || o;
      if (c == 1) overG += o;
    }
    over += any;
  }
  EXPECT_EQ(stats[int(Mask::All)][kPooled].over[0].pixels, over);
  EXPECT_EQ(stats[int(Mask::All)][1].over[0].pixels, overG);
  EXPECT_DOUBLE_EQ(stats[int(Mask::All)][kPooled].over[0].fraction, double(over) / double(p.pixels()));
}

// relMSE and SMAPE against a direct evaluation in double: valo divides each term in float (and
// sums in double), so they agree to float's rounding of a term.
TEST(ErrorStats, RelMseAndSmapeEqualADirectEvaluation) {
  for (int kind = 0; kind < 5; ++kind) {
    const ImagePair p = generatedPair(kind, 40u + unsigned(kind));
    const MaskedStats stats = errorStats(p, {0.01});
    for (Mask mask : kMasks)
      for (int c = 0; c < 3; ++c) {
        double rel = 0, smape = 0;
        std::size_t values = 0;
        for (std::size_t i = 0; i < p.pixels(); ++i) {
          if (mask != Mask::All && p.masks()[i] != mask) continue;
          ++values;  // non-finite pairs count as values and add nothing, as for MAE
          const double r = p.plane(false, Channel(c))[i], t = p.plane(true, Channel(c))[i];
          if (!std::isfinite(r) || !std::isfinite(t)) continue;
          const double d = std::fabs(t - r);
          rel += d * d / (r * r + 0.01);
          if (std::fabs(r) + std::fabs(t) > 0) smape += 2 * d / (std::fabs(r) + std::fabs(t));
        }
        if (values == 0) continue;
        const ErrorStats& e = stats[int(mask)][c];
        const std::string what =
            "kind " + std::to_string(kind) + " mask " + maskName(mask) + " channel " + std::to_string(c);
        expectRelative(e.relmse, rel / double(values), 1e-6, what + " relMSE");
        expectRelative(e.smape, smape / double(values), 1e-6, what + " SMAPE");
      }
  }
}

TEST(ErrorStats, NonFiniteValuesAreOverEveryThreshold) {
  Pair pair = generate(4, 21);
  plantNonFinite(pair, false);
  const ImagePair p(pair.ref, pair.test);
  const std::vector<double> thresholds = {-1.0, 0.0, 1e-40, 0.02};
  const MaskedStats stats = errorStats(p, thresholds);
  for (int c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < thresholds.size(); ++k) {
      std::size_t over = 0;
      for (std::size_t i = 0; i < p.pixels(); ++i) {
        const float r = p.plane(false, Channel(c))[i], t = p.plane(true, Channel(c))[i];
        over += !std::isfinite(r) || !std::isfinite(t) || std::fabs(t - r) > float(thresholds[k]);
      }
      EXPECT_EQ(stats[int(Mask::All)][c].over[k].pixels, over) << "channel " << c << " threshold " << thresholds[k];
    }
}

}  // namespace
}  // namespace valo::compare

namespace valo::compare {
namespace {

TEST(ErrorStats, NonFiniteCoverageIsANonFinitePixelThatNoGatePasses) {
  // Equal images but for the coverage of one pixel: NaN or Inf there once moved the pixel out of
  // the interior (NaN > 0 is false), and interior gates passed.
  for (const float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity()})
    for (const bool inTest : {true, false}) {
      Pair pair = generate(1, 4);
      pair.test = pair.ref;
      for (std::size_t i = 3; i < pair.ref.image.pixels().size(); i += 4)
        pair.ref.image.pixels()[i] = pair.test.image.pixels()[i] = 1.0f;
      (inTest ? pair.test : pair.ref).image.at(7, 5, 3) = bad;
      const ImagePair p(pair.ref, pair.test);
      EXPECT_FALSE(p.finite());
      const Comparison c = compareImages(p, {});
      EXPECT_EQ(c.metrics[int(Mask::Interior)].pixels, p.pixels()) << bad << (inTest ? " in test" : " in reference");
      EXPECT_EQ(c.metrics[int(Mask::Interior)].nonfinitePixels, 1u) << bad;
      const auto gate = evaluateGate(parseGate("interior.max<1e-6"), throughJson(c.metrics));
      EXPECT_FALSE(gate[0].pass) << bad << ": " << gate[0].reason;
    }
}

}  // namespace
}  // namespace valo::compare
