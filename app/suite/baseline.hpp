#pragma once
// Regression gating against a baseline run (docs/suite.md, "Baselines"): a case fails when a
// chosen metric got worse than in the baseline's results.json by more than a tolerance,
//   --regress interior.rmse:5%      (relative)    --regress flip.mean:0.002   (absolute)
// "Worse" is larger, except for psnr and ssim, where it is smaller. A NaN value never passes.
#include <optional>
#include <string>
#include <vector>

#include "app/suite/suite_results.hpp"
#include "compare/gate.hpp"

namespace valo::suite {

struct RegressTerm {
  std::string text;          // as written
  compare::GateTerm metric;  // the metric path (its op and bound unused)
  double tolerance = 0;
  bool relative = false;
  bool higherIsBetter = false;
};

// Throws scene::InputError naming the term.
RegressTerm parseRegress(const std::string& text);

// Each term checked for one case: `metrics` against the same case in the baseline (nullptr: the
// case is new and nothing is checked; a baseline case without metrics fails every term).
std::vector<RegressionResult> checkRegressions(const std::vector<RegressTerm>& terms, const compare::Metrics& metrics,
                                               const CaseResult* baselineCase);

}  // namespace valo::suite
