#pragma once
// JUnit XML from results.json (docs/suite.md, "Outputs"): one <testcase> per case, in one
// <testsuite> per suite; a failed case carries each failing gate term and regression with its
// value in <failure>, a case that could not run its error in <error>. Written with pugixml.
#include <string>

#include "app/suite/suite_results.hpp"

namespace valo::suite {

std::string junitXml(const SuiteResults& results);

}  // namespace valo::suite
