#include "app/studies/stress_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "compare/metrics.hpp"

namespace valo::studies {
namespace {

using compare::jsonNumber;

// NaN ranks above every number: a frame whose error is unknown is the worst.
double ranked(double error) { return std::isnan(error) ? INFINITY : error; }

// Per category, the frame with the largest realtime max error and the case with the largest
// float-evaluation error: what the closing summary quotes.
struct CategoryWorst {
  const StressCaseReport* realtimeCase = nullptr;
  const StressFrame* frame = nullptr;
  const StressCaseReport* floatCase = nullptr;
};

std::map<std::string, CategoryWorst> worstPerCategory(const StressReport& report) {
  std::map<std::string, CategoryWorst> worst;
  for (const StressCaseReport& c : report.cases) {
    CategoryWorst& w = worst[c.category];
    for (const StressFrame& f : c.realtime)
      if (!f.error && (!w.frame || ranked(f.maxError) > ranked(w.frame->maxError))) w.realtimeCase = &c, w.frame = &f;
    if (!w.floatCase || ranked(c.floatEvaluation.maxError) > ranked(w.floatCase->floatEvaluation.maxError))
      w.floatCase = &c;
  }
  return worst;
}

nlohmann::json toJson(const StressBounds& b) {
  nlohmann::json j = {{"realtime", b.realtime},
                      {"unexplained_coverage", b.unexplainedCoverage},
                      {"float_evaluation", b.floatEvaluation},
                      {"invariance", b.invariance}};
  if (b.peakMiB > 0) j["peak_mib"] = b.peakMiB;
  if (b.outliers > 0 || b.driverOutliers > 0) j["outliers"] = b.outliers, j["outlier_max"] = b.outlierMax;
  if (b.driverOutliers > 0) j["driver_outliers"] = b.driverOutliers;
  return j;
}

nlohmann::json toJson(const StressFrame& f) {
  nlohmann::json j = {{"technique", f.technique}, {"backend", f.backend}};
  if (f.error) {
    j["error"] = *f.error;
    return j;
  }
  j.update({{"non_finite", f.nonFinite},
            {"max_error", jsonNumber(f.maxError)},
            {"at", {f.maxX, f.maxY}},
            {"mean_error", jsonNumber(f.meanError)},
            {"interior", f.interior},
            {"over_bound", f.overBound},
            {"at_edges", f.atEdges},
            {"coverage_differs", f.coverageDiffers},
            {"unexplained_coverage", f.unexplainedCoverage}});
  if (f.visibilityDiffers) j["visibility_differs"] = *f.visibilityDiffers;
  return j;
}

nlohmann::json toJson(const StressCaseReport& c) {
  const FloatEvaluation& fe = c.floatEvaluation;
  nlohmann::json j = {{"name", c.name},
                      {"category", c.category},
                      {"description", c.description},
                      {"bounds", toJson(c.bounds)},
                      {"float_evaluation",
                       {{"samples", fe.samples},
                        {"max_error", jsonNumber(fe.maxError)},
                        {"over_bound", fe.overBound},
                        {"world_space_max_error", jsonNumber(fe.worldSpaceMaxError)},
                        {"non_finite", fe.nonFinite}}},
                      {"realtime", nlohmann::json::array()},
                      {"triangles", c.triangles},
                      {"reference_non_finite", c.referenceNonFinite},
                      {"peak_mib", c.peakMiB},
                      {"seconds", c.seconds},
                      {"failures", c.failures},
                      {"passed", c.passed()}};
  if (c.maxSpecular) j["max_specular"] = *c.maxSpecular;
  if (c.visibility)
    j["visibility"] = {{"tessellation", c.visibility->first}, {"exact_vs_tessellated", c.visibility->second}};
  if (c.minNdotL) j["min_n_dot_l"] = *c.minNdotL;
  if (c.minNdotV) j["min_n_dot_v"] = *c.minNdotV;
  for (const StressFrame& f : c.realtime) j["realtime"].push_back(toJson(f));
  if (!c.invariantTo.empty()) {
    j["invariant_to"] = c.invariantTo;
    nlohmann::json& inv = j["invariance"] = nlohmann::json::object();
    for (const auto& [frame, difference] : c.invariance) inv[frame] = jsonNumber(difference);
  }
  return j;
}

std::string frameName(const StressFrame& f) { return f.technique + "." + f.backend; }
std::string number(double v) { return fmt::format("{:.3g}", v); }

// The first table's realtime column: the worst frame, or "error" where one could not render.
std::string worstFrame(const StressCaseReport& c) {
  const StressFrame* worst = nullptr;
  for (const StressFrame& f : c.realtime) {
    if (f.error) return "error";
    if (!worst || ranked(f.maxError) > ranked(worst->maxError)) worst = &f;
  }
  return worst ? fmt::format("{} ({})", number(worst->maxError), frameName(*worst)) : "–";
}

std::size_t nonFiniteValues(const StressCaseReport& c) {
  std::size_t n = c.referenceNonFinite + c.floatEvaluation.nonFinite;
  for (const StressFrame& f : c.realtime) n += f.nonFinite;
  return n;
}

}  // namespace

double StressCaseReport::worstInvariance() const {
  double w = 0;
  for (const auto& [frame, difference] : invariance) w = std::max(w, ranked(difference));
  return w;
}

int StressReport::casesPassed() const {
  return int(std::count_if(cases.begin(), cases.end(), [](const StressCaseReport& c) { return c.passed(); }));
}

nlohmann::json toJson(const StressReport& report) {
  nlohmann::json j = {{"schema", "valo.stress/1"},        {"backends", report.backends},
                      {"cases", nlohmann::json::array()}, {"cases_passed", report.casesPassed()},
                      {"passed", report.passed()},        {"worst", nlohmann::json::object()}};
  for (const StressCaseReport& c : report.cases) j["cases"].push_back(toJson(c));
  for (const auto& [category, w] : worstPerCategory(report)) {
    nlohmann::json& out = j["worst"][category];
    if (w.frame)
      out["realtime"] = {{"case", w.realtimeCase->name},
                         {"frame", frameName(*w.frame)},
                         {"max_error", jsonNumber(w.frame->maxError)},
                         {"bound", w.realtimeCase->bounds.realtime}};
    out["float_evaluation"] = {{"case", w.floatCase->name},
                               {"max_error", jsonNumber(w.floatCase->floatEvaluation.maxError)},
                               {"world_space_max_error", jsonNumber(w.floatCase->floatEvaluation.worldSpaceMaxError)},
                               {"bound", w.floatCase->bounds.floatEvaluation}};
  }
  return j;
}

std::string markdown(const StressReport& report) {
  std::ostringstream md;
  md << "# valo stress\n\n"
     << "Each case through the double reference, the realtime backends ("
     << fmt::format("{}", fmt::join(report.backends, ", "))
     << ") against the ray-cast of their technique, and a float evaluation of the reference's samples. Errors are "
        "|difference| relative to max(1, |reference|). See docs/stress.md.\n\n"
     << fmt::format("**{}**: {} of {} cases within their bounds.\n\n", report.passed() ? "passed" : "FAILED",
                    report.casesPassed(), report.cases.size())
     << "| case | category | NaN/Inf | realtime max error (worst frame) | bound | float eval: render / world space | "
        "bound | invariance | peak MiB | s | status |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const StressCaseReport& c : report.cases) {
    const std::string invariance =
        c.invariantTo.empty() ? "–" : fmt::format("{} vs {}", number(c.worstInvariance()), c.invariantTo);
    md << fmt::format("| {} | {} | {} | {} | {} | {} / {} | {} | {} | {:.0f} | {:.1f} | {} |\n", c.name, c.category,
                      nonFiniteValues(c), worstFrame(c), number(c.bounds.realtime), number(c.floatEvaluation.maxError),
                      number(c.floatEvaluation.worldSpaceMaxError), number(c.bounds.floatEvaluation), invariance,
                      c.peakMiB, c.seconds, c.passed() ? "ok" : "**FAIL**");
  }
  md << "\n## Cases\n\n";
  for (const StressCaseReport& c : report.cases) {
    md << fmt::format("- **{}**: {}.", c.name, c.description);
    if (c.minNdotL) md << fmt::format(" Smallest positive N·L met: {:.3g}.", *c.minNdotL);
    if (c.minNdotV) md << fmt::format(" Smallest positive N·V met: {:.3g}.", *c.minNdotV);
    if (c.triangles > 0) md << fmt::format(" {} triangles.", c.triangles);
    for (const std::string& f : c.failures) md << "\n  - FAIL: " << f;
    md << "\n";
  }
  md << "\n## Worst case per category\n\n| category | realtime: case, frame, max error / bound | float evaluation: "
        "case, max error / bound |\n"
        "|---|---|---|\n";
  for (const auto& [category, w] : worstPerCategory(report)) {
    const std::string realtime = w.frame
                                     ? fmt::format("{}, {}, {} / {}", w.realtimeCase->name, frameName(*w.frame),
                                                   number(w.frame->maxError), number(w.realtimeCase->bounds.realtime))
                                     : "–";
    md << fmt::format("| {} | {} | {}, {} / {} |\n", category, realtime, w.floatCase->name,
                      number(w.floatCase->floatEvaluation.maxError), number(w.floatCase->bounds.floatEvaluation));
  }
  return md.str();
}

}  // namespace valo::studies
