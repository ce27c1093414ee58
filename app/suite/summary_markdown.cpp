#include "app/suite/summary_markdown.hpp"

#include <fmt/format.h>

namespace valo::suite {
namespace {

// "–" when the case has no metrics (it could not run).
std::string number(const std::optional<double>& x) { return x ? fmt::format("{:.3g}", *x) : "–"; }

std::optional<double> interior(const CaseResult& c, double compare::ErrorStats::*statistic) {
  if (!c.metrics) return std::nullopt;
  return (*c.metrics)[int(compare::Mask::Interior)].channels[compare::kPooled].*statistic;
}

std::optional<double> flipMean(const CaseResult& c) {
  if (!c.metrics || !(*c.metrics)[int(compare::Mask::All)].flip) return std::nullopt;
  return (*c.metrics)[int(compare::Mask::All)].flip->mean;
}

}  // namespace

std::string summaryMarkdown(const SuiteResults& results) {
  const Summary& s = results.summary;
  std::string md = fmt::format("# valo suite `{}`: {}\n\n", results.suite.name,
                               s.failed + s.errors + s.mismatchesFailed == 0 ? "passed" : "FAILED");
  md += fmt::format(
      "{} cases: **{} passed**, **{} failed**, {} could not run; {} unchanged since the last run "
      "(--incremental). References: {} rendered, {} from the cache, {} reused within the run{}.\n\n",
      s.cases, s.passed, s.failed, s.errors, s.unchanged, s.references.rendered, s.references.cache, s.references.run,
      s.references.cacheDiscarded
          ? fmt::format("; {} unreadable or mismatched cache entries were discarded and rendered again",
                        s.references.cacheDiscarded)
          : "");
  if (results.baseline) md += fmt::format("Baseline: `{}`.\n\n", results.baseline->file);
  bool header = false;
  for (const CaseResult& c : results.cases) {
    if (!failsRun(c.status)) continue;
    if (!header) md += "## Failures\n\n| case | what failed |\n|---|---|\n", header = true;
    std::string what = c.status == CaseStatus::Error ? "error: " + c.error : "";
    if (c.status == CaseStatus::Fail)
      for (const std::string& f : c.failures) what += fmt::format("{}`{}`", what.empty() ? "" : "<br>", f);
    md += fmt::format("| `{}` | {} |\n", c.id, what);
  }
  md +=
      "\n## Cases\n\n| case | status | interior RMSE | interior max | silhouette px | FLIP mean | ms |\n"
      "|---|---|---|---|---|---|---|\n";
  for (const CaseResult& c : results.cases)
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |\n", c.id, nameOf(kCaseStatusNames, c.status),
                      number(interior(c, &compare::ErrorStats::rmse)), number(interior(c, &compare::ErrorStats::max)),
                      c.metrics ? std::to_string((*c.metrics)[int(compare::Mask::Silhouette)].pixels) : "–",
                      number(flipMean(c)), c.realtime ? fmt::format("{:.2f}", c.realtime->ms) : "–");
  if (!results.mismatches.empty()) {
    md += "\n## Mismatch tests\n\n| frame | must differ from | gate | result |\n|---|---|---|---|\n";
    for (const MismatchResult& m : results.mismatches) {
      std::string result = m.status == MismatchStatus::Error ? "error: " + m.error : "";
      for (const compare::GateResult& g : m.gates)
        result += fmt::format("{}{} {}", result.empty() ? "" : "<br>", g.pass ? "pass" : "**FAIL**",
                              g.pass ? fmt::format("{:.6g}", g.value.value_or(0)) : g.reason);
      md += fmt::format("| `{}` | `{}` | `{}` | {} |\n", m.check.b, m.check.a, m.check.gate, result);
    }
  }
  return md;
}

}  // namespace valo::suite
