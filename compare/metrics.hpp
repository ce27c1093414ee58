#pragma once
// The metrics of one comparison, per mask: the error statistics of each channel, SSIM and FLIP.
// They are what gates and regressions read, and the "metrics" object of a comparison's JSON
// (valo.compare/1) and of each case of a suite's results (valo.results/1), docs/compare.md,
// "Metrics". This file is the one place that writes and reads them as JSON.

#include <array>
#include <cstddef>
#include <optional>

#include <nlohmann/json.hpp>

#include "compare/bias_test.hpp"
#include "compare/error_histogram.hpp"
#include "compare/error_stats.hpp"
#include "compare/flip.hpp"
#include "compare/position_deviation.hpp"
#include "compare/ssim.hpp"
#include "scene/json_reader.hpp"

namespace valo::compare {

struct FlipStats {
  double mean = 0, max = 0;  // NaN when a pixel of the mask holds NaN or Inf
  int maxX = -1, maxY = -1;
};

struct MaskMetrics {
  std::size_t pixels = 0;
  std::size_t nonfinitePixels = 0;  // a NaN or Inf in either image
  std::array<ErrorStats, kStatChannels> channels{};
  SsimMean ssim;
  std::optional<FlipStats> flip;  // when FLIP was computed
  std::vector<ShiftCount> shift;  // the shift(R,T) tolerances a gate asked for (compare.hpp)
  std::vector<BiasStats> bias;    // all only: the bias(α) tests over several frames (compare.hpp)
};

// Indexed by the Mask value.
using Metrics = std::array<MaskMetrics, 4>;

nlohmann::json toJson(const Metrics& metrics);
Metrics readMetrics(const scene::JsonNode& node);

nlohmann::json toJson(const FlipSettings& flip);
FlipSettings readFlipSettings(const scene::JsonNode& node);

// The histogram of one mask ("mask" names it).
nlohmann::json toJson(const ErrorHistogram& histogram, Mask mask);
ErrorHistogram readErrorHistogram(const scene::JsonNode& node);

// A JSON number or, for NaN and ±Inf (which JSON lacks), the strings "nan", "inf", "-inf"; and
// back. readNumber throws scene::InputError naming the member for anything else.
nlohmann::json jsonNumber(double value);
nlohmann::json jsonNumber(const std::optional<double>& value);  // null when absent
std::optional<double> numberFromJson(const nlohmann::json& value);
double readNumber(const scene::JsonNode& node);
std::optional<double> readOptionalNumber(const scene::JsonNode& node);  // null: absent

// The key of an over(T) threshold in the JSON: T's shortest round-trip decimal form.
std::string thresholdKey(double threshold);

}  // namespace valo::compare
