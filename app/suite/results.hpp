#pragma once
// The files a suite's results are written as: results.json (suite_results.hpp), junit.xml,
// summary.md and report/, written together so that they always agree; and the
// digests that tie each case's record to the files it names.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "app/suite/html_report.hpp"
#include "app/suite/suite_results.hpp"

namespace valo::suite {

// Every file a case's record names, relative to its output folder.
std::vector<std::string> caseFiles(const CaseResult& c);

// The digest of each file of a case's record, read back from disk (each file once). A case is
// kept by --incremental, and merged by valo merge, only when every file it consists of still has
// the digest its record holds: an interrupted run may have overwritten some of them with another
// configuration's before it could write results.json.
class FileDigests {
 public:
  explicit FileDigests(std::filesystem::path output) : output_(std::move(output)) {}

  // "" when the file does not exist or cannot be read.
  const std::string& of(const std::string& file);
  // The first file of `c` that is missing or differs from its recorded digest ("(no digests)"
  // when the record has none); nothing when all match.
  std::optional<std::string> mismatch(const CaseResult& c);

 private:
  std::filesystem::path output_;
  std::map<std::string, std::string> digests_;
};

// Counts of the cases by status, of the references by where they came from, and of the
// mismatch tests.
Summary summarize(const std::vector<CaseResult>& cases, const std::vector<MismatchResult>& mismatches = {});

// results.json, junit.xml, summary.md and the report (html_report.hpp) into `output` (each
// atomically).
void writeSuiteOutputs(const SuiteResults& results, const std::filesystem::path& output, const ReportOptions& report);

// results.json alone, for a checkpoint of a run still going (RunOptions::checkpoint).
void writeCheckpoint(const SuiteResults& results, const std::filesystem::path& output);

// 0 when every case and mismatch test passed, 1 when any failed or could not be run.
int exitCodeOf(const SuiteResults& results);

}  // namespace valo::suite
