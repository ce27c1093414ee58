#pragma once
// Gates: pass/fail expressions over the metrics (docs/compare.md, "Gates").
//
//   interior.max<2e-4,interior.rmse<1e-5,flip.mean<0.05,over(0.01).fraction<0.001
//
// A term is [mask.][channel.]metric[.statistic] OP number with OP one of < <= > >=. The mask
// defaults to "all", the channel to "rgb" (R, G, B pooled). A term fails when its value is NaN,
// when its mask holds a non-finite value (NaN never passes), or when the comparison is false.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/metrics.hpp"
#include "scene/enum_names.hpp"
#include "scene/json_reader.hpp"

namespace valo::compare {

enum class GateOp : std::uint8_t { Less, LessEqual, Greater, GreaterEqual };
inline constexpr scene::EnumNames<GateOp, 4> kGateOpNames{
    {{GateOp::Less, "<"}, {GateOp::LessEqual, "<="}, {GateOp::Greater, ">"}, {GateOp::GreaterEqual, ">="}}};

// The metrics a term can read: those of a channel (ErrorStats), then those of the image.
// (Laid out by hand: a table reads best as one.)
// clang-format off
enum class GateMetric : std::uint8_t {
  Mae, Mse, Rmse, Max, Psnr, Relmse, Smape, P50, P95, P99, P999, Nonfinite, Over,  // per channel
  Ssim, Flip,                                                                      // of the image
};
inline constexpr scene::EnumNames<GateMetric, 15> kGateMetricNames{{
    {GateMetric::Mae, "mae"},            {GateMetric::Mse, "mse"},            {GateMetric::Rmse, "rmse"},
    {GateMetric::Max, "max"},            {GateMetric::Psnr, "psnr"},          {GateMetric::Relmse, "relmse"},
    {GateMetric::Smape, "smape"},        {GateMetric::P50, "p50"},            {GateMetric::P95, "p95"},
    {GateMetric::P99, "p99"},            {GateMetric::P999, "p999"},          {GateMetric::Nonfinite, "nonfinite"},
    {GateMetric::Over, "over"},          {GateMetric::Ssim, "ssim"},          {GateMetric::Flip, "flip"}}};
// clang-format on
constexpr bool perChannel(GateMetric m) { return m != GateMetric::Ssim && m != GateMetric::Flip; }

// over: count | fraction; flip: mean | max; ssim: mean; the others have none.
enum class GateStatistic : std::uint8_t { None, Count, Fraction, Mean, Max };
inline constexpr scene::EnumNames<GateStatistic, 5> kGateStatisticNames{{{GateStatistic::None, ""},
                                                                         {GateStatistic::Count, "count"},
                                                                         {GateStatistic::Fraction, "fraction"},
                                                                         {GateStatistic::Mean, "mean"},
                                                                         {GateStatistic::Max, "max"}}};

struct GateTerm {
  std::string text;  // as written
  Mask mask = Mask::All;
  int channel = kPooled;  // a stat channel (error_stats.hpp); ssim and flip have none
  GateMetric metric = GateMetric::Max;
  GateStatistic statistic = GateStatistic::None;
  double overThreshold = 0;
  GateOp op = GateOp::Less;
  double bound = 0;
};

// Parses a comma-separated gate. Throws scene::InputError naming the term and what is wrong.
std::vector<GateTerm> parseGate(std::string_view expression);

// The over(T) thresholds the terms need computed.
std::vector<double> overThresholds(const std::vector<GateTerm>& terms);

// The value a term reads, or nullopt when the metrics lack it (an over(T) threshold that was not
// computed, FLIP when it was not run).
std::optional<double> gateValue(const GateTerm& term, const Metrics& metrics);

struct GateResult {
  std::string term;
  std::optional<double> value;
  bool pass = false;
  std::string reason;  // why it failed; "" when it passed
};

std::vector<GateResult> evaluateGate(const std::vector<GateTerm>& terms, const Metrics& metrics);

// The "gates" array of a comparison's JSON, and back.
nlohmann::json toJson(const std::vector<GateResult>& results);
std::vector<GateResult> readGateResults(const scene::JsonNode& node);

}  // namespace valo::compare
