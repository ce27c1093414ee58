#include "app/suite/summary_markdown.hpp"

#include <fmt/format.h>

#include "compare/gate.hpp"

namespace valo::suite {
namespace {

// A metric from a case as text: "–" when absent, "nan"/"inf" as stored.
std::string metric(const nlohmann::json& c, const char* mask, const char* name) {
  if (!c.contains("metrics")) return "–";
  const nlohmann::json& m = c["metrics"];
  const nlohmann::json* v = nullptr;
  if (std::string(name) == "flip") {
    if (m.contains(mask) && m[mask].contains("flip")) v = &m[mask]["flip"]["mean"];
  } else if (m.contains(mask) && m[mask].contains("rgb") && m[mask]["rgb"].contains(name)) {
    v = &m[mask]["rgb"][name];
  }
  if (!v) return "–";
  const auto x = compare::numberFromJson(*v);
  return x ? fmt::format("{:.3g}", *x) : v->dump();
}

}  // namespace

std::string summaryMarkdown(const nlohmann::json& results) {
  const nlohmann::json& s = results["summary"];
  const nlohmann::json& refs = s["references"];
  std::string md = fmt::format("# valo suite `{}`: {}\n\n", results["suite"]["name"].get<std::string>(),
                               s["failed"].get<std::size_t>() + s["errors"].get<std::size_t>() == 0 ? "passed" : "FAILED");
  md += fmt::format("{} cases: **{} passed**, **{} failed**, {} could not run; {} unchanged since the last run "
                    "(--incremental). References: {} rendered, {} from the cache, {} reused within the run{}.\n\n",
                    s["cases"].get<std::size_t>(), s["passed"].get<std::size_t>(), s["failed"].get<std::size_t>(),
                    s["errors"].get<std::size_t>(), s["unchanged"].get<std::size_t>(), refs["rendered"].get<std::size_t>(),
                    refs["cache"].get<std::size_t>(), refs["run"].get<std::size_t>(),
                    refs.value("cache_discarded", 0) ? fmt::format("; {} unreadable or mismatched cache entries were discarded and "
                                                                   "rendered again", refs["cache_discarded"].get<std::size_t>())
                                                     : "");
  if (!results["baseline"].is_null())
    md += fmt::format("Baseline: `{}`.\n\n", results["baseline"]["file"].get<std::string>());
  bool header = false;
  for (const auto& c : results["cases"]) {
    const std::string status = c.value("status", "error");
    if (status == "pass") continue;
    if (!header) md += "## Failures\n\n| case | what failed |\n|---|---|\n", header = true;
    std::string what = status == "error" ? "error: " + c.value("error", "") : "";
    if (status == "fail")
      for (const auto& f : c["failures"]) what += fmt::format("{}`{}`", what.empty() ? "" : "<br>", f.get<std::string>());
    md += fmt::format("| `{}` | {} |\n", c["id"].get<std::string>(), what);
  }
  md += "\n## Cases\n\n| case | status | interior RMSE | interior max | silhouette px | FLIP mean | ms |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& c : results["cases"]) {
    const std::string silhouette =
        c.contains("metrics") ? std::to_string(c["metrics"]["silhouette"]["pixels"].get<std::size_t>()) : "–";
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} |\n", c["id"].get<std::string>(), c.value("status", "error"),
                      metric(c, "interior", "rmse"), metric(c, "interior", "max"), silhouette, metric(c, "all", "flip"),
                      c.contains("realtime") ? fmt::format("{:.2f}", c["realtime"]["ms"].get<double>()) : "–");
  }
  return md;
}

}  // namespace valo::suite
