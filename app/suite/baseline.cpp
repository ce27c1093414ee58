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
    throw scene::InputError(fmt::format("--regress '{}': {}", text, at == std::string::npos ? reason : reason.substr(at + 3)));
  }
  t.higherIsBetter = t.metric.metric == "psnr" || t.metric.metric == "ssim";
  return t;
}

nlohmann::json checkRegressions(const std::vector<RegressTerm>& terms, const nlohmann::json& metrics,
                                const nlohmann::json* baselineMetrics) {
  nlohmann::json out = nlohmann::json::array();
  for (const RegressTerm& t : terms) {
    nlohmann::json r = {{"term", t.text}};
    const std::optional<double> value = compare::gateValue(t.metric, metrics);
    r["value"] = value ? compare::jsonNumber(*value) : nlohmann::json();
    if (!baselineMetrics) {
      r["pass"] = true;
      r["reason"] = "not in the baseline";
      out.push_back(r);
      continue;
    }
    const std::optional<double> old = compare::gateValue(t.metric, *baselineMetrics);
    r["baseline"] = old ? compare::jsonNumber(*old) : nlohmann::json();
    if (!value || std::isnan(*value)) {
      r["pass"] = false;
      r["reason"] = value ? "the value is NaN" : "the metric is missing";
    } else if (!old || std::isnan(*old)) {
      // Nothing to measure a regression from: a term that cannot be checked does not pass.
      r["pass"] = false;
      r["reason"] = old ? "the baseline value is NaN" : "the baseline has no value for it";
    } else if (!std::isfinite(*value) || !std::isfinite(*old)) {
      // An infinity (PSNR of identical images, max of a non-finite pixel) compares as a limit:
      // the same one is no change, and no tolerance is finite next to it.
      const bool worse = t.higherIsBetter ? *value < *old : *value > *old;
      r["change"] = *value == *old ? nlohmann::json(0.0) : nlohmann::json();
      r["pass"] = !worse;
      if (worse) r["reason"] = fmt::format("{} → {}: worse", *old, *value);
    } else {
      // Signed worsening: > 0 is worse.
      const double worse = t.higherIsBetter ? *old - *value : *value - *old;
      const double allowed = t.relative ? t.tolerance * std::fabs(*old) : t.tolerance;
      r["change"] = *old != 0 ? compare::jsonNumber((*value - *old) / std::fabs(*old)) : nlohmann::json();
      r["pass"] = worse <= allowed;
      if (worse > allowed)
        r["reason"] = fmt::format("{} → {}: worse by {:.4g}, more than the {} allowed", *old, *value, worse,
                                  t.relative ? fmt::format("{}%", t.tolerance * 100) : fmt::format("{}", t.tolerance));
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace valo::suite
