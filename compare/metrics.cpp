#include "compare/metrics.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace valo::compare {
namespace {

// A pixel [x, y], each at least `lowest` (-1 where an empty mask has no such pixel).
std::array<int, 2> readPixel(const scene::JsonNode& node, int lowest) {
  if (node.expectArray() != 2) node.fail("must be [x, y]");
  return {node[0].integer(lowest, std::numeric_limits<int>::max()),
          node[1].integer(lowest, std::numeric_limits<int>::max())};
}

// The statistics of one channel; pixels and nonfinitePixels are the mask's (MaskMetrics).
nlohmann::json toJson(const ErrorStats& e) {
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
  if (!e.local.empty()) {
    j["local"] = nlohmann::json::array();
    for (const LocalError& l : e.local)
      j["local"].push_back({{"size", l.size}, {"mean", jsonNumber(l.mean)}, {"at", {l.x, l.y}}});
  }
  if (e.maxX >= 0) {
    j["max_pixel"] = {e.maxX, e.maxY};
    j["max_channel"] = e.maxChannel;
    j["max_ref"] = jsonNumber(e.maxRef);
    j["max_test"] = jsonNumber(e.maxTest);
  }
  return j;
}

ErrorStats readErrorStats(const scene::JsonNode& n) {
  ErrorStats e;
  e.values = n.at("values").count();
  e.nonfinite = n.at("nonfinite").count();
  e.mae = readNumber(n.at("mae"));
  e.mse = readNumber(n.at("mse"));
  e.rmse = readNumber(n.at("rmse"));
  e.max = readNumber(n.at("max"));
  e.peak = readNumber(n.at("peak"));
  e.psnr = readNumber(n.at("psnr"));
  e.relmse = readNumber(n.at("relmse"));
  e.smape = readNumber(n.at("smape"));
  for (std::size_t i = 0; i < kPercentiles.size(); ++i)
    e.percentiles[i] = float(readNumber(n.at(std::array{"p50", "p95", "p99", "p999"}[i])));
  const scene::JsonNode over = n.at("over");
  for (const std::string& key : over.keys()) {
    const scene::JsonNode o = over.at(key);
    OverCount c;
    const auto [end, ec] = std::from_chars(key.data(), key.data() + key.size(), c.threshold);
    if (ec != std::errc() || end != key.data() + key.size()) o.fail("must be named by a threshold");
    c.pixels = o.at("count").count();
    c.fraction = o.at("fraction").number();
    e.over.push_back(c);
  }
  if (const auto local = n.find("local"))
    for (std::size_t i = 0, count = local->expectArray(); i < count; ++i) {
      const scene::JsonNode l = (*local)[i];
      const auto [x, y] = readPixel(l.at("at"), -1);
      e.local.push_back({l.at("size").integer(1, std::numeric_limits<int>::max()), readNumber(l.at("mean")), x, y});
    }
  if (const auto pixel = n.find("max_pixel")) {
    const auto [x, y] = readPixel(*pixel, 0);
    e.maxX = x, e.maxY = y;
    e.maxChannel = n.at("max_channel").integer(0, kStatChannels - 1);
    e.maxRef = float(readNumber(n.at("max_ref")));
    e.maxTest = float(readNumber(n.at("max_test")));
  }
  return e;
}

}  // namespace

nlohmann::json toJson(const Metrics& metrics) {
  nlohmann::json j = nlohmann::json::object();
  for (Mask mask : kMasks) {
    const MaskMetrics& m = metrics[int(mask)];
    nlohmann::json entry = {{"pixels", m.pixels}, {"nonfinite_pixels", m.nonfinitePixels}};
    for (int ch = 0; ch < kStatChannels; ++ch) entry[statChannelName(ch)] = toJson(m.channels[ch]);
    entry["ssim"] = jsonNumber(m.ssim.mean);
    entry["ssim_pixels"] = m.ssim.pixels;
    if (m.flip) {
      entry["flip"] = {{"mean", jsonNumber(m.flip->mean)}, {"max", jsonNumber(m.flip->max)}};
      if (m.flip->maxX >= 0) entry["flip"]["max_pixel"] = {m.flip->maxX, m.flip->maxY};
    }
    if (!m.bias.empty()) {
      entry["bias"] = nlohmann::json::array();
      for (const BiasStats& b : m.bias)
        entry["bias"].push_back({{"alpha", b.alpha},
                                 {"frames", b.frames},
                                 {"threshold", b.threshold},
                                 {"tests", b.tests},
                                 {"rejected", b.rejected},
                                 {"count", b.pixels},
                                 {"fraction", b.fraction},
                                 {"min_p", b.minP},
                                 {"min_pixel", {b.minX, b.minY}}});
    }
    if (!m.shift.empty()) {
      entry["shift"] = nlohmann::json::array();
      for (const ShiftCount& c : m.shift)
        entry["shift"].push_back(
            {{"radius", c.radius}, {"threshold", c.threshold}, {"count", c.pixels}, {"fraction", c.fraction}});
    }
    j[maskName(mask)] = entry;
  }
  return j;
}

Metrics readMetrics(const scene::JsonNode& node) {
  Metrics metrics;
  for (Mask mask : kMasks) {
    const scene::JsonNode n = node.at(maskName(mask));
    MaskMetrics& m = metrics[int(mask)];
    m.pixels = n.at("pixels").count();
    m.nonfinitePixels = n.at("nonfinite_pixels").count();
    for (int ch = 0; ch < kStatChannels; ++ch) {
      m.channels[ch] = readErrorStats(n.at(statChannelName(ch)));
      m.channels[ch].pixels = m.pixels, m.channels[ch].nonfinitePixels = m.nonfinitePixels;
    }
    m.ssim.mean = readNumber(n.at("ssim"));
    if (const auto pixels = n.find("ssim_pixels")) m.ssim.pixels = pixels->count();
    if (const auto flip = n.find("flip")) {
      FlipStats f;
      f.mean = readNumber(flip->at("mean"));
      f.max = readNumber(flip->at("max"));
      if (const auto pixel = flip->find("max_pixel")) {
        const auto [x, y] = readPixel(*pixel, 0);
        f.maxX = x, f.maxY = y;
      }
      m.flip = f;
    }
    if (const auto bias = n.find("bias"))
      for (std::size_t i = 0, count = bias->expectArray(); i < count; ++i) {
        const scene::JsonNode b = (*bias)[i];
        BiasStats s;
        s.alpha = b.at("alpha").number();
        s.frames = b.at("frames").integer(2, std::numeric_limits<int>::max());
        s.threshold = b.at("threshold").number();
        s.tests = b.at("tests").count();
        s.rejected = b.at("rejected").count();
        s.pixels = b.at("count").count();
        s.fraction = b.at("fraction").number();
        s.minP = b.at("min_p").number();
        const auto [x, y] = readPixel(b.at("min_pixel"), -1);
        s.minX = x, s.minY = y;
        m.bias.push_back(s);
      }
    if (const auto shift = n.find("shift"))
      for (std::size_t i = 0, count = shift->expectArray(); i < count; ++i) {
        const scene::JsonNode c = (*shift)[i];
        m.shift.push_back({int(c.at("radius").integer(0, std::numeric_limits<int>::max())), c.at("threshold").number(),
                           c.at("count").count(), c.at("fraction").number()});
      }
  }
  return metrics;
}

nlohmann::json toJson(const FlipSettings& flip) {
  nlohmann::json j = {{"mode", flip.hdr ? "hdr" : "ldr"}, {"pixels_per_degree", flip.pixelsPerDegree}};
  if (flip.hdr)
    j["exposures"] = {{"start", flip.startExposure},
                      {"stop", flip.stopExposure},
                      {"count", flip.exposureCount},
                      {"source", flip.exposureSource},
                      {"tone_mapper", "aces"}};
  return j;
}

FlipSettings readFlipSettings(const scene::JsonNode& node) {
  FlipSettings f;
  f.hdr = node.at("mode").choice({"ldr", "hdr"}) == "hdr";
  f.pixelsPerDegree = node.at("pixels_per_degree").number();
  if (f.hdr) {
    const scene::JsonNode e = node.at("exposures");
    f.startExposure = e.at("start").number();
    f.stopExposure = e.at("stop").number();
    f.exposureCount = e.at("count").integer(0, std::numeric_limits<int>::max());
    f.exposureSource = e.at("source").string();
  }
  return f;
}

nlohmann::json toJson(const ErrorHistogram& h, Mask mask) {
  return {{"mask", maskName(mask)},  {"log10_min", h.log10Min},
          {"log10_max", h.log10Max}, {"bins_per_decade", h.binsPerDecade},
          {"counts", h.counts},      {"zero", h.zero},
          {"below", h.below},        {"above", h.above},
          {"nonfinite", h.nonfinite}};
}

ErrorHistogram readErrorHistogram(const scene::JsonNode& node) {
  ErrorHistogram h;
  h.log10Min = node.at("log10_min").number();
  h.log10Max = node.at("log10_max").number();
  h.binsPerDecade = node.at("bins_per_decade").integer(1, 1000);
  const scene::JsonNode counts = node.at("counts");
  for (std::size_t i = 0, n = counts.expectArray(); i < n; ++i) h.counts.push_back(counts[i].count());
  h.zero = node.at("zero").count();
  h.below = node.at("below").count();
  h.above = node.at("above").count();
  h.nonfinite = node.at("nonfinite").count();
  return h;
}

nlohmann::json jsonNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

nlohmann::json jsonNumber(const std::optional<double>& value) { return value ? jsonNumber(*value) : nlohmann::json(); }

std::optional<double> numberFromJson(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (value == "inf") return std::numeric_limits<double>::infinity();
  if (value == "-inf") return -std::numeric_limits<double>::infinity();
  return std::nullopt;
}

double readNumber(const scene::JsonNode& node) {
  const std::optional<double> x = numberFromJson(node.json());
  if (!x) node.fail(fmt::format("must be a number, \"nan\", \"inf\" or \"-inf\" (got {})", node.json().dump()));
  return *x;
}

std::optional<double> readOptionalNumber(const scene::JsonNode& node) {
  if (node.json().is_null()) return std::nullopt;
  return readNumber(node);
}

std::string thresholdKey(double threshold) { return fmt::format("{}", threshold); }

}  // namespace valo::compare
