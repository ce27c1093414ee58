#pragma once
// OUTPUT/report/ from results.json (docs/suite.md, "The report"). index.html holds the page, its
// script, Chart.js (from npm, embedded at build time) and one row per case: what the summary,
// the filters and the sorting need. The rest comes in pieces the page loads when it shows them,
// as scripts beside it (report/data/*.js: a page opened from disk may load scripts, not fetch
// files): each mask's metrics, and the full records in blocks of kReportBlock cases. Images are
// the run's own PNGs, linked relatively. A self-contained report inlines every piece and image
// into index.html instead: one file to mail or attach, for small suites.
//
// The diff viewer (app/web/diff_viewer.js) shows a case's values where the report holds them: a
// pixels piece per case, the reference's and the frame's linear RGB as compared and the pixels
// left out, zlib-compressed (the browser inflates it). Which cases get one is ReportPixels.
#include <cstddef>
#include <filesystem>

#include "app/suite/suite_results.hpp"
#include "scene/enum_names.hpp"

namespace valo::suite {

inline constexpr std::size_t kReportBlock = 100;  // cases per report/data/cases-K.js

// Cases with a pixels piece: those that did not pass (at most kReportPixelCases of them, the
// first in the suite's order), every case, or none. A piece takes about 25 bytes a pixel before
// compression; frames over kReportPixelLimit pixels never get one.
enum class ReportPixels : std::uint8_t { Failed, All, None };
inline constexpr scene::EnumNames<ReportPixels, 3> kReportPixelsNames{
    {{ReportPixels::Failed, "failed"}, {ReportPixels::All, "all"}, {ReportPixels::None, "none"}}};
inline constexpr std::size_t kReportPixelCases = 100;
inline constexpr std::size_t kReportPixelLimit = std::size_t(1) << 22;

struct ReportOptions {
  bool selfContained = false;
  ReportPixels pixels = ReportPixels::Failed;
};

// `output` is the folder the results' file paths are relative to. Each file is written
// atomically, index.html last; pieces of an earlier, larger report are removed. The cases are
// turned into JSON one at a time (a large suite's document would not fit in memory twice). A
// missing image is left out of a self-contained report (the page says so when the case is shown).
void writeReport(const SuiteResults& results, const std::filesystem::path& output, const ReportOptions& options);

}  // namespace valo::suite
