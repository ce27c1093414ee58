#include "compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

namespace valo::compare {
namespace {

nlohmann::json statsJson(const ErrorStats& e) {
  nlohmann::json over = nlohmann::json::object();
  for (const OverCount& o : e.over) over[thresholdKey(o.threshold)] = {{"count", o.pixels}, {"fraction", o.fraction}};
  nlohmann::json j = {{"values", e.values},
                      {"nonfinite", e.nonfinite},
                      {"mae", jsonNumber(e.mae)},
                      {"mse", jsonNumber(e.mse)},
                      {"rmse", jsonNumber(e.rmse)},
                      {"max", jsonNumber(e.max)},
                      {"peak", jsonNumber(e.peak)},
                      {"psnr", jsonNumber(e.psnr)},
                      {"relmse", jsonNumber(e.relmse)},
                      {"smape", jsonNumber(e.smape)},
                      {"p50", jsonNumber(e.percentiles[0])},
                      {"p95", jsonNumber(e.percentiles[1])},
                      {"p99", jsonNumber(e.percentiles[2])},
                      {"p999", jsonNumber(e.percentiles[3])},
                      {"over", over}};
  if (e.maxX >= 0) {
    j["max_pixel"] = {e.maxX, e.maxY};
    j["max_channel"] = e.maxChannel;
    j["max_ref"] = jsonNumber(e.maxRef);
    j["max_test"] = jsonNumber(e.maxTest);
  }
  return j;
}

nlohmann::json inputJson(const ComparedImage& image, bool coverage) {
  return {{"file", image.label},
          {"width", image.image.width()},
          {"height", image.image.height()},
          {"channels", image.image.channels()},
          {"encoding", image.encoding == Encoding::Display ? "display (sRGB, decoded to linear)" : "linear"},
          {"coverage", coverage ? "A" : "none (treated as fully covered)"}};
}

}  // namespace

Comparison compareImages(const ImagePair& pair, const CompareOptions& options) {
  Comparison c;
  c.width = pair.width(), c.height = pair.height();
  std::vector<double> thresholds = options.thresholds;
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  // Side by side, so that each one's tasks fill the cores where the other's wait on memory
  // (BM_MetricsWithoutFlip 13.51 -> 13.28 ms, median of 25 alternated runs).
  tbb::parallel_invoke([&] { c.stats = errorStats(pair, thresholds); },
                       [&] {
                         if (options.ssim) c.ssim = meanSsim(pair);
                       });
  for (Mask mask : kMasks) {
    c.pixels[int(mask)] = c.stats[int(mask)][kPooled].pixels;
    c.nonfinitePixels[int(mask)] = c.stats[int(mask)][kPooled].nonfinitePixels;
  }
  if (options.flip) {
    c.hasFlip = true;
    c.flip = flip(pair, options.flipOptions);
    std::array<double, 4> sum{};
    std::array<bool, 4> nan{};
    for (std::size_t p = 0; p < pair.pixels(); ++p) {
      const float e = c.flip.error[p];
      for (const int m : {int(pair.masks()[p]), int(Mask::All)}) {
        sum[m] += e;
        FlipStats& f = c.flipStats[m];
        nan[m] = nan[m] || std::isnan(e);
        if (e > f.max) f.max = e, f.maxX = int(p % pair.width()), f.maxY = int(p / pair.width());
      }
    }
    for (int m = 0; m < 4; ++m) {
      FlipStats& f = c.flipStats[m];
      f.mean = c.pixels[m] ? sum[m] / double(c.pixels[m]) : 0.0;
      if (nan[m]) f.mean = f.max = std::numeric_limits<double>::quiet_NaN();
    }
  }
  return c;
}

nlohmann::json toJson(const Comparison& c, const ComparedImage& reference, const ComparedImage& test,
                      const ImagePair& pair) {
  nlohmann::json j;
  j["schema"] = kCompareSchema;
  j["inputs"] = {{"reference", inputJson(reference, pair.coverage(false))}, {"test", inputJson(test, pair.coverage(true))}};
  j["coverage"] = pair.coverage(false) || pair.coverage(true)
                      ? "masks from the coverage channels (A > 0)"
                      : "no coverage channel in either image: every pixel is interior";
  if (reference.encoding != test.encoding) {
    const ComparedImage& display = reference.encoding == Encoding::Display ? reference : test;
    j["warnings"] = {fmt::format("{} is a display image (sRGB) and {} linear: the display one is decoded to linear light, "
                                 "but it was clamped to [0, 1] and quantized when it was encoded, which the metrics then "
                                 "count as error; compare like with like (EXR with EXR, PNG with PNG)",
                                 display.label, (&display == &reference ? test : reference).label)};
  }
  nlohmann::json metrics = nlohmann::json::object();
  for (Mask mask : kMasks) {
    const int m = int(mask);
    nlohmann::json entry = {{"pixels", c.pixels[m]}, {"nonfinite_pixels", c.nonfinitePixels[m]}};
    for (int ch = 0; ch < kStatChannels; ++ch) entry[statChannelName(ch)] = statsJson(c.stats[m][ch]);
    entry["ssim"] = jsonNumber(c.ssim[m].mean);
    entry["ssim_pixels"] = c.ssim[m].pixels;
    if (c.hasFlip) {
      const FlipStats& f = c.flipStats[m];
      entry["flip"] = {{"mean", jsonNumber(f.mean)}, {"max", jsonNumber(f.max)}};
      if (f.maxX >= 0) entry["flip"]["max_pixel"] = {f.maxX, f.maxY};
    }
    metrics[maskName(mask)] = entry;
  }
  if (c.hasFlip) {
    j["flip"] = {{"mode", c.flip.hdr ? "hdr" : "ldr"}, {"pixels_per_degree", c.flip.pixelsPerDegree}};
    if (c.flip.hdr)
      j["flip"]["exposures"] = {{"start", c.flip.startExposure},
                                {"stop", c.flip.stopExposure},
                                {"count", c.flip.exposureCount},
                                {"source", c.flip.exposureSource},
                                {"tone_mapper", "aces"}};
  }
  j["metrics"] = metrics;
  return j;
}

}  // namespace valo::compare
