#pragma once
// report/index.html from results.json (docs/suite.md, "Report"): one self-contained page, the
// results and every image of the cases inlined, Chart.js (from npm, embedded at build time) and
// the page's own script (app/web/report.js) with it. It opens from disk with no network.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "app/suite/suite_results.hpp"

namespace valo::suite {

// `output` is the folder the results' file paths are relative to; a missing image is left out
// (the page says so when that case is opened).
// `json` is toJson(results), which the page reads.
std::string htmlReport(const SuiteResults& results, const nlohmann::json& json, const std::filesystem::path& output);

}  // namespace valo::suite
