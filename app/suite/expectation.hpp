#pragma once
// Expectation lists (docs/gating.md, "Expectations"), as Mozilla's reftest manifests'
// fails-if and random-if: cases known to fail under a condition, each with a note and an expiry
// date. A case that fails as expected is a known failure, reported and not failing the run; one
// that passes where a failure was expected fails it (an unexpected pass), so that the
// expectation is removed once the bug is fixed; an expired expectation no longer applies and
// fails the cases it matches.

#include <string>
#include <vector>

#include "app/suite/suite_results.hpp"
#include "scene/json_reader.hpp"

namespace valo::suite {

// One comparison of a condition: KEY == VALUE, KEY != VALUE, or KEY ~ TEXT (KEY contains TEXT).
struct Condition {
  std::string key, op, value;
};

struct Expectation {
  std::string text;                          // "cases GLOB when CONDITION: expect fail", for messages
  std::string cases = "*";                   // a glob over case ids (fnmatch)
  std::vector<std::vector<Condition>> when;  // ORs of ANDs; empty: always
  CaseStatus expect = CaseStatus::Fail;      // Fail, Error, or Flaky for "random" (any outcome)
  std::string note, expires;                 // expires: YYYY-MM-DD, the last day it applies (UTC)
};

// The keys a condition may name: a case's matrix, its driver, and the machine's platform.
inline const std::vector<std::string> kConditionKeys = {"scene",         "technique",    "lighting", "backend",
                                                        "interpolation", "tessellation", "size",     "against",
                                                        "driver",        "platform"};

// Reads the suite's "expectations". Throws scene::InputError naming the key.
std::vector<Expectation> readExpectations(const scene::JsonNode& node);

// This machine, as the `platform` key reads it: "linux-x86_64".
std::string platformName();

// Settles a case's status by the first expectation that matches it (its id, its configuration,
// and `platform`): Fail or Error as expected (or any non-pass for random) becomes KnownFail, with
// a warning; a pass where a failure was expected becomes Fail; an expired one fails the case.
void applyExpectations(const std::vector<Expectation>& expectations, const std::string& platform,
                       const std::string& today, CaseResult& entry);

}  // namespace valo::suite
