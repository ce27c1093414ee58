#include "app/suite/baseline.hpp"

#include <cmath>

#include <fmt/format.h>

#include "scene/error.hpp"

namespace valo::suite {

RegressTerm parseRegress(const std::string& text) {
  RegressTerm t;
  t.text = text;
  const auto colon = text.rfind(':');
  if (colon == std::string::npos)
    throw scene::InputError(fmt::format("--regress '{}': expected METRIC:TOLERANCE, e.g. interior.rmse:5%", text));
  const std::string path = text.substr(0, colon);
  std::string tolerance = text.substr(colon + 1);
  if ((t.relative = !tolerance.empty() && tolerance.back() == '%')) tolerance.pop_back();
  char* end = nullptr;
  t.tolerance = std::strtod(tolerance.c_str(), &end);
  if (tolerance.empty() || *end != '\0' || !std::isfinite(t.tolerance) || t.tolerance < 0)
    throw scene::InputError(fmt::format("--regress '{}': tolerance '{}' is not a number ≥ 0 (or a percentage)", text,
                                        text.substr(colon + 1)));
  if (t.relative) t.tolerance /= 100;
  try {
    t.metric = compare::parseGate(path + "<0").front();
  } catch (const scene::InputError& e) {
    // The gate parser's reason, after its "gate term '…': ".
    const std::string reason = e.what();
    const auto at = reason.find("': ");
    throw scene::InputError(
        fmt::format("--regress '{}': {}", text, at == std::string::npos ? reason : reason.substr(at + 3)));
  }
  t.higherIsBetter = compare::higherIsBetter(t.metric.metric);
  return t;
}

std::vector<RegressionResult> checkRegressions(const std::vector<RegressTerm>& terms, const compare::Metrics& metrics,
                                               const CaseResult* baselineCase) {
  std::vector<RegressionResult> out;
  for (const RegressTerm& t : terms) {
    RegressionResult& r = out.emplace_back();
    r.term = t.text;
    r.value = compare::gateValue(t.metric, metrics);
    if (!baselineCase) {
      r.pass = true;
      r.reason = "not in the baseline";
      continue;
    }
    if (baselineCase->metrics) r.baseline = compare::gateValue(t.metric, *baselineCase->metrics);
    const std::optional<double>&value = r.value, &old = r.baseline;
    if (!value || std::isnan(*value)) {
      r.reason = value ? "the value is NaN" : "the metric is missing";
    } else if (!old || std::isnan(*old)) {
      // Nothing to measure a regression from: a term that cannot be checked does not pass.
      r.reason = old ? "the baseline value is NaN" : "the baseline has no value for it";
      if (!baselineCase->metrics)
        r.reason = fmt::format("the baseline case has no metrics (its status: {})",
                               nameOf(kCaseStatusNames, baselineCase->status));
    } else if (!std::isfinite(*value) || !std::isfinite(*old)) {
      // An infinity (PSNR of identical images, max of a non-finite pixel) compares as a limit:
      // the same one is no change, and no tolerance is finite next to it.
      const bool worse = t.higherIsBetter ? *value < *old : *value > *old;
      if (*value == *old) r.change = 0.0;
      r.pass = !worse;
      if (worse) r.reason = fmt::format("{} → {}: worse", *old, *value);
    } else {
      // Signed worsening: > 0 is worse.
      const double worse = t.higherIsBetter ? *old - *value : *value - *old;
      const double allowed = t.relative ? t.tolerance * std::fabs(*old) : t.tolerance;
      if (*old != 0) r.change = (*value - *old) / std::fabs(*old);
      r.pass = worse <= allowed;
      if (worse > allowed)
        r.reason = fmt::format("{} → {}: worse by {:.4g}, more than the {} allowed", *old, *value, worse,
                               t.relative ? fmt::format("{}%", t.tolerance * 100) : fmt::format("{}", t.tolerance));
    }
  }
  return out;
}

}  // namespace valo::suite
