// The metrics' JSON (compare/metrics.hpp): what a suite's results file holds must be read back
// as exactly the values the comparison computed, and a damaged file must be an error that names
// the member.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compare/compare.hpp"
#include "scene/error.hpp"
#include "tests/compare/metrics_json.hpp"

namespace valo::compare {
namespace {

// A 24x16 HDR pair with a disc of coverage, noise, one NaN and one +Inf in the test image.
ImagePair noisyPair() {
  scene::Image ref(24, 16), test(24, 16);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 4.0f), noise(-0.05f, 0.05f);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x) {
      const bool inRef = std::hypot(x - 11.5, y - 7.5) < 6, inTest = std::hypot(x - 12.5, y - 7.5) < 6;
      for (int c = 0; c < 3; ++c) {
        ref.at(x, y, c) = inRef ? u(rng) : 0.0f;
        test.at(x, y, c) = inTest ? ref.at(x, y, c) + noise(rng) : 0.0f;
      }
      ref.at(x, y, 3) = inRef, test.at(x, y, 3) = inTest;
    }
  test.at(12, 8, 0) = std::nanf("");
  test.at(3, 3, 1) = INFINITY;
  return ImagePair({ref, Encoding::Linear, "ref"}, {test, Encoding::Linear, "test"});
}

TEST(MetricsJson, ReadsBackEveryValueAGateOrRegressionCanName) {
  const ImagePair pair = noisyPair();
  CompareOptions options;
  options.thresholds = {0.01, 0.025, 1e-7};
  for (Mask mask : kMasks)
    for (int channel = 0; channel < kStatChannels; ++channel) options.local.push_back({mask, channel, 3});
  options.shifts = {{1, 0.02}};
  Comparison c = compareImages(pair, options);
  c.metrics[int(Mask::All)].bias.push_back({4, 0.01, 8.4e-4, 12, 2, 1, 0.25, 3e-9, 1, 0});
  const Metrics back = throughJson(c.metrics);
  // Serialized again, the read-back metrics are the same document (every member, NaN and Inf).
  const nlohmann::json written = toJson(c.metrics), again = toJson(back);
  EXPECT_TRUE(written == again) << nlohmann::json::diff(written, again).dump();
  // Every term's value, read from the comparison and from the file, is the same double.
  std::size_t terms = 0;
  for (const auto& mask : allNames(kMaskNames))
    for (const char* channel : {"rgb", "r", "g", "b", "y"})
      for (const auto& metric : allNames(kGateMetricNames)) {
        std::string term = mask + ".";
        if (metric == "over")
          term += std::string(channel) + ".over(0.025).count";
        else if (metric == "local")
          term += std::string(channel) + ".local(3)";
        else if (metric == "shift")
          term += "shift(1,0.02).count";
        else if (metric == "bias")
          term += "bias(0.01).fraction";
        else if (metric == "ssim" || metric == "flip")
          term += metric;
        else
          term += std::string(channel) + "." + metric;
        const GateTerm t = parseGate(term + "<1").front();
        const auto a = gateValue(t, c.metrics), b = gateValue(t, back);
        if (metric == "bias" && mask != "all") {  // computed over the whole image only
          EXPECT_FALSE(a || b) << term;
          ++terms;
          continue;
        }
        ASSERT_TRUE(a && b) << term;
        EXPECT_TRUE(*a == *b || (std::isnan(*a) && std::isnan(*b))) << term << ": " << *a << " vs " << *b;
        ++terms;
      }
  EXPECT_EQ(terms, 4u * 5u * kGateMetricNames.size());
  // The pair holds what the values are checked against: two non-finite pixels in all.
  EXPECT_EQ(back[int(Mask::All)].nonfinitePixels, 2u);
  EXPECT_TRUE(std::isinf(back[int(Mask::All)].channels[kPooled].max));
}

TEST(MetricsJson, ADamagedMemberIsAnErrorNamingIt) {
  const Comparison c = compareImages(noisyPair(), {});
  nlohmann::json j = toJson(c.metrics);
  const auto message = [](const nlohmann::json& doc) {
    try {
      readMetrics(scene::JsonDocument::parse(doc.dump(1), "results.json")->root());
    } catch (const scene::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json text = j;
  text["interior"]["rgb"]["rmse"] = "small";
  EXPECT_NE(message(text).find("interior.rgb.rmse: must be a number, \"nan\", \"inf\" or \"-inf\""), std::string::npos)
      << message(text);
  nlohmann::json missing = j;
  missing["background"].erase("pixels");
  EXPECT_NE(message(missing).find("background: missing required key \"pixels\""), std::string::npos)
      << message(missing);
  nlohmann::json negative = j;
  negative["all"]["g"]["values"] = -3;
  EXPECT_NE(message(negative).find("all.g.values: must be an integer ≥ 0"), std::string::npos) << message(negative);
  nlohmann::json over = j;
  over["all"]["rgb"]["over"] = {{"a lot", {{"count", 1}, {"fraction", 0.5}}}};
  EXPECT_NE(message(over).find("must be named by a threshold"), std::string::npos) << message(over);
}

}  // namespace
}  // namespace valo::compare
