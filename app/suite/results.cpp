#include "app/suite/results.hpp"

#include "app/suite/content_hash.hpp"
#include "app/suite/html_report.hpp"
#include "app/suite/junit.hpp"
#include "app/suite/summary_markdown.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::suite {

std::vector<std::string> caseFiles(const CaseResult& c) {
  std::vector<std::string> files;
  if (c.reference) files.insert(files.end(), {c.reference->exr, c.reference->png});
  if (c.realtime) files.insert(files.end(), {c.realtime->exr, c.realtime->png});
  if (c.files) files.insert(files.end(), {c.files->heatmap, c.files->signedMap, c.files->strip, c.files->metrics});
  return files;
}

const std::string& FileDigests::of(const std::string& file) {
  auto [it, added] = digests_.try_emplace(file);
  if (added && std::filesystem::is_regular_file(output_ / file)) {
    try {
      it->second = ContentHash().addFile(output_ / file).hex();
    } catch (const scene::InputError&) {
    }
  }
  return it->second;
}

std::optional<std::string> FileDigests::mismatch(const CaseResult& c) {
  const std::vector<std::string> files = caseFiles(c);
  if (files.empty() || c.digests.empty()) return "(no digests)";
  for (const std::string& f : files) {
    const auto recorded = c.digests.find(f);
    if (f.empty() || recorded == c.digests.end() || recorded->second != of(f)) return f;
  }
  return std::nullopt;
}

Summary summarize(const std::vector<CaseResult>& cases, const std::vector<MismatchResult>& mismatches) {
  Summary s;
  s.mismatches = mismatches.size();
  for (const MismatchResult& m : mismatches) s.mismatchesFailed += m.status != MismatchStatus::Pass;
  s.cases = cases.size();
  for (const CaseResult& c : cases) {
    (c.status == CaseStatus::Fail        ? s.failed
     : c.status == CaseStatus::Error     ? s.errors
     : c.status == CaseStatus::KnownFail ? s.knownFailures
                                         : s.passed)++;
    s.flaky += c.status == CaseStatus::Flaky;
    s.warned += !c.warnings.empty();
    if (c.incremental) {
      ++s.unchanged;
    } else if (c.reference) {
      ++(c.reference->source == ReferenceSource::Rendered ? s.references.rendered
         : c.reference->source == ReferenceSource::Cache  ? s.references.cache
                                                          : s.references.run);
      s.references.cacheDiscarded += c.reference->cacheDiscarded.has_value();
    }
  }
  return s;
}

void writeSuiteOutputs(const SuiteResults& results, const std::filesystem::path& output, const ReportOptions& report) {
  std::filesystem::create_directories(output / "report");
  scene::writeTextAtomically(output / "junit.xml", junitXml(results));
  scene::writeTextAtomically(output / "summary.md", summaryMarkdown(results));
  writeReport(results, output, report);
  // Last: an interrupted run leaves the previous results.json, which --incremental trusts.
  writeResultsFile(results, output / "results.json");
}

void writeCheckpoint(const SuiteResults& results, const std::filesystem::path& output) {
  writeResultsFile(results, output / "results.json");
}

int exitCodeOf(const SuiteResults& results) {
  const Summary& s = results.summary;
  return s.failed + s.errors + s.mismatchesFailed == 0 ? 0 : 1;
}

}  // namespace valo::suite
