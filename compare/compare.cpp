#include "compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <tbb/parallel_invoke.h>

namespace valo::compare {
namespace {

nlohmann::json inputJson(const ComparedImage& image, bool coverage) {
  return {{"file", image.label},
          {"width", image.image.width()},
          {"height", image.image.height()},
          {"channels", image.image.channels()},
          {"encoding", image.encoding == Encoding::Display ? "display (sRGB, decoded to linear)" : "linear"},
          {"coverage", coverage ? "A" : "none (treated as fully covered)"}};
}

}  // namespace

void requestFor(const std::vector<GateTerm>& terms, CompareOptions& options) {
  const auto add = [](auto& list, const auto& item) {
    if (std::find(list.begin(), list.end(), item) == list.end()) list.push_back(item);
  };
  for (const GateTerm& t : terms) {
    if (t.metric == GateMetric::Over) add(options.thresholds, t.threshold);
    if (t.metric == GateMetric::Local) add(options.local, LocalRequest{t.mask, t.channel, t.size});
    if (t.metric == GateMetric::Shift) add(options.shifts, ShiftRequest{t.size, t.threshold});
    if (t.metric == GateMetric::Bias) add(options.biasAlphas, t.threshold);
  }
}

Comparison compareImages(const ImagePair& pair, const CompareOptions& options) {
  Comparison c;
  c.width = pair.width(), c.height = pair.height();
  std::vector<double> thresholds = options.thresholds;
  std::sort(thresholds.begin(), thresholds.end());
  thresholds.erase(std::unique(thresholds.begin(), thresholds.end()), thresholds.end());
  MaskedStats stats;
  std::array<SsimMean, 4> ssim{};
  // Side by side, so that each one's tasks fill the cores where the other's wait on memory
  // (docs/performance.md, "Metrics").
  tbb::parallel_invoke([&] { stats = errorStats(pair, thresholds); },
                       [&] {
                         if (options.ssim) ssim = meanSsim(pair);
                       });
  for (Mask mask : kMasks) {
    MaskMetrics& m = c.metrics[int(mask)];
    m.channels = std::move(stats[int(mask)]);
    m.pixels = m.channels[kPooled].pixels;
    m.nonfinitePixels = m.channels[kPooled].nonfinitePixels;
    m.ssim = ssim[int(mask)];
  }
  for (const LocalRequest& l : options.local)
    c.metrics[int(l.mask)].channels[l.channel].local.push_back(localError(pair, l));
  for (const ShiftRequest& s : options.shifts) {
    const std::array<ShiftCount, 4> counts = positionDeviation(pair, s.radius, s.threshold);
    for (int m = 0; m < 4; ++m) c.metrics[m].shift.push_back(counts[m]);
  }
  if (options.flip) {
    c.flip = flip(pair, options.flipOptions);
    std::array<FlipStats, 4> f{};
    std::array<double, 4> sum{};
    std::array<bool, 4> nan{};
    for (std::size_t p = 0; p < pair.pixels(); ++p) {
      const float e = c.flip->error[p];
      if (pair.masks()[p] == Mask::Ignored) continue;
      for (const int m : {int(pair.masks()[p]), int(Mask::All)}) {
        sum[m] += e;
        nan[m] = nan[m] || std::isnan(e);
        if (e > f[m].max) f[m].max = e, f[m].maxX = int(p % pair.width()), f[m].maxY = int(p / pair.width());
      }
    }
    for (int m = 0; m < 4; ++m) {
      const std::size_t pixels = c.metrics[m].pixels;
      f[m].mean = pixels ? sum[m] / double(pixels) : 0.0;
      if (nan[m]) f[m].mean = f[m].max = std::numeric_limits<double>::quiet_NaN();
      c.metrics[m].flip = f[m];
    }
  }
  return c;
}

std::string coverageNote(const ImagePair& pair) {
  return pair.coverage(false) || pair.coverage(true) ? "masks from the coverage channels (A > 0)"
                                                     : "no coverage channel in either image: every pixel is interior";
}

std::vector<std::string> warnings(const ComparedImage& reference, const ComparedImage& test) {
  if (reference.encoding == test.encoding) return {};
  const ComparedImage& display = reference.encoding == Encoding::Display ? reference : test;
  return {
      fmt::format("{} is a display image (sRGB) and {} linear: the display one is decoded to linear light, "
                  "but it was clamped to [0, 1] and quantized when it was encoded, which the metrics then "
                  "count as error; compare like with like (EXR with EXR, PNG with PNG)",
                  display.label, (&display == &reference ? test : reference).label)};
}

nlohmann::json toJson(const Comparison& c, const ComparedImage& reference, const ComparedImage& test,
                      const ImagePair& pair, const std::vector<GateResult>& gates) {
  nlohmann::json j;
  j["schema"] = kCompareSchema;
  j["inputs"] = {{"reference", inputJson(reference, pair.coverage(false))},
                 {"test", inputJson(test, pair.coverage(true))}};
  j["coverage"] = coverageNote(pair);
  if (auto w = warnings(reference, test); !w.empty()) j["warnings"] = w;
  if (c.flip) j["flip"] = toJson(static_cast<const FlipSettings&>(*c.flip));
  j["metrics"] = toJson(c.metrics);
  j["gates"] = toJson(gates);
  j["pass"] = std::all_of(gates.begin(), gates.end(), [](const GateResult& g) { return g.pass; });
  return j;
}

}  // namespace valo::compare
