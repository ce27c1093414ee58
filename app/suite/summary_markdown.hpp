#pragma once
// summary.md from results.json: what a CI job summary shows (GitHub's $GITHUB_STEP_SUMMARY, or
// any Markdown viewer): the counts, every failing case with its failing terms, then one line per
// case with its headline numbers.
#include <string>

#include "app/suite/suite_results.hpp"

namespace valo::suite {

std::string summaryMarkdown(const SuiteResults& results);

}  // namespace valo::suite
