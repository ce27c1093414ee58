#pragma once
// One of the thesis' claims as `valo figures` measures it (docs/figures.md).
#include <limits>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "app/studies/timing_verdict.hpp"

namespace valo::studies {

// One of the thesis' claims, with the criterion it is judged by and the numbers measured (a JSON
// object of the claim's own shape, for readers only). `holds`: the criterion on errors, which sets
// the exit code (a claim on cost alone always holds). A cost claim also has a verdict from timings
// (timing_verdict.hpp), which is reported and never fails the run: machines differ, and a busy one
// cannot tell.
// The one number of a claim's that its criterion bounds: what `valo figures --sweep` plots.
struct ClaimMeasure {
  std::string pointer;  // a JSON pointer (RFC 6901) into the claim's numbers
  double bound = 0;     // the criterion's threshold on it (a ratio's 1: "costs less")
};

struct Claim {
  std::string claim, criterion;
  bool holds = false;
  std::optional<Verdict> verdict;  // a cost claim's; otherwise that of `holds`
  nlohmann::json numbers;
  ClaimMeasure measure;

  Verdict verdictOf() const { return verdict.value_or(holds ? Verdict::Supports : Verdict::Contradicts); }
  // The measure's value; NaN where the numbers hold none there (an object no pixel sees).
  double measured() const {
    const nlohmann::json::json_pointer at(measure.pointer);
    return numbers.contains(at) && numbers.at(at).is_number() ? numbers.at(at).get<double>()
                                                              : std::numeric_limits<double>::quiet_NaN();
  }
};

// A ratio's interval and a median's, as figures.json writes them.
inline nlohmann::json ratioJson(const RatioInterval& r) {
  return {{"median_ratio", r.ratio}, {"ci95", {r.low, r.high}}};
}
inline nlohmann::json medianJson(const RatioInterval& m) { return {{"median", m.ratio}, {"ci95", {m.low, m.high}}}; }

}  // namespace valo::studies
