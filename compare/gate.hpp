#pragma once
// Gates: pass/fail expressions over the metrics (docs/compare.md, "Gates"; docs/gating.md).
//
//   interior.max<2e-4,interior.rmse<1e-5,flip.mean<0.05,over(0.01).fraction<0.001
//   warn:local(8)<1e-3,shift(1,0.02).count<=0,1e-5<=interior.rmse<1e-4
//
// A term is [warn:][mask.][channel.]metric[.statistic] OP number with OP one of < <= > >=. The
// mask defaults to "all", the channel to "rgb" (R, G, B pooled). A term fails when its value is
// NaN, when its mask holds a non-finite value (NaN never passes), or when the comparison is false.
//
// A ranged term, LOW OP metric OP HIGH (both < or <=, or both > or >=), bounds the metric on both
// sides, as Mozilla's reftest fuzzy(min-max) does: past the worse end it fails; past the better
// end it is an unexpected pass, which fails too, so that a budget nobody needs any more gets
// tightened. A warn: term is reported but never fails the gate, except where its value is missing
// or not finite: NaN fails every term.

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
  Mae, Mse, Rmse, Max, Psnr, Relmse, Smape, P50, P95, P99, P999, Nonfinite, Over, Local,  // per channel
  Ssim, Flip, Shift, Bias,                                                                // of the image
};
inline constexpr scene::EnumNames<GateMetric, 18> kGateMetricNames{{
    {GateMetric::Mae, "mae"},            {GateMetric::Mse, "mse"},            {GateMetric::Rmse, "rmse"},
    {GateMetric::Max, "max"},            {GateMetric::Psnr, "psnr"},          {GateMetric::Relmse, "relmse"},
    {GateMetric::Smape, "smape"},        {GateMetric::P50, "p50"},            {GateMetric::P95, "p95"},
    {GateMetric::P99, "p99"},            {GateMetric::P999, "p999"},          {GateMetric::Nonfinite, "nonfinite"},
    {GateMetric::Over, "over"},          {GateMetric::Local, "local"},        {GateMetric::Ssim, "ssim"},
    {GateMetric::Flip, "flip"},          {GateMetric::Shift, "shift"},        {GateMetric::Bias, "bias"}}};
// clang-format on
constexpr bool perChannel(GateMetric m) {
  return m != GateMetric::Ssim && m != GateMetric::Flip && m != GateMetric::Shift && m != GateMetric::Bias;
}
// PSNR and SSIM grow as images agree; every other metric shrinks.
constexpr bool higherIsBetter(GateMetric m) { return m == GateMetric::Psnr || m == GateMetric::Ssim; }

// The largest local(N) window and shift(R, T) radius a term may ask for.
inline constexpr int kMaxLocalSize = 1024, kMaxShiftRadius = 8;

// over, shift: fraction | count; bias: count | fraction; flip: mean | max; ssim, local: mean;
// the others have none.
enum class GateStatistic : std::uint8_t { None, Count, Fraction, Mean, Max };
inline constexpr scene::EnumNames<GateStatistic, 5> kGateStatisticNames{{{GateStatistic::None, ""},
                                                                         {GateStatistic::Count, "count"},
                                                                         {GateStatistic::Fraction, "fraction"},
                                                                         {GateStatistic::Mean, "mean"},
                                                                         {GateStatistic::Max, "max"}}};

struct GateTerm {
  std::string text;  // as written
  bool warn = false;
  Mask mask = Mask::All;
  int channel = kPooled;  // a stat channel (error_stats.hpp); ssim, flip and shift have none
  GateMetric metric = GateMetric::Max;
  GateStatistic statistic = GateStatistic::None;
  double threshold = 0;      // over(T), shift(R,T); bias(α)
  int size = 0;              // local(N), shift(R,T)
  GateOp op = GateOp::Less;  // the budget: the value must satisfy `value op bound`
  double bound = 0;
  // A ranged term's better end: a value that does not satisfy `value tighterOp tighterBound` is
  // an unexpected pass.
  std::optional<GateOp> tighterOp;
  double tighterBound = 0;
};

// Parses a comma-separated gate (commas inside parentheses belong to the term). Throws
// scene::InputError naming the term and what is wrong.
std::vector<GateTerm> parseGate(std::string_view expression);

// The over(T) thresholds the terms need computed.
std::vector<double> overThresholds(const std::vector<GateTerm>& terms);

// The value a term reads, or nullopt when the metrics lack it (an over(T) threshold that was not
// computed, FLIP when it was not run).
std::optional<double> gateValue(const GateTerm& term, const Metrics& metrics);

enum class GateOutcome : std::uint8_t { Pass, Fail, UnexpectedPass };
inline constexpr scene::EnumNames<GateOutcome, 3> kGateOutcomeNames{
    {{GateOutcome::Pass, "pass"}, {GateOutcome::Fail, "fail"}, {GateOutcome::UnexpectedPass, "unexpected-pass"}}};

struct GateResult {
  std::string term;
  std::optional<double> value;
  bool pass = false;  // the term lets the gate pass: its outcome is Pass, or it is a warning
  GateOutcome outcome = GateOutcome::Fail;
  bool warn = false;   // a warn: term
  std::string reason;  // why its outcome is not Pass; "" when it is

  // A warn: term whose outcome is not Pass: reported, not failing.
  bool warning() const { return warn && outcome != GateOutcome::Pass; }
};

std::vector<GateResult> evaluateGate(const std::vector<GateTerm>& terms, const Metrics& metrics);

// The "gates" array of a comparison's JSON, and back.
nlohmann::json toJson(const std::vector<GateResult>& results);
std::vector<GateResult> readGateResults(const scene::JsonNode& node);

}  // namespace valo::compare
