#pragma once
// One of the thesis' claims as `valo figures` measures it (docs/figures.md).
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
struct Claim {
  std::string claim, criterion;
  bool holds = false;
  std::optional<Verdict> verdict;  // a cost claim's; otherwise that of `holds`
  nlohmann::json numbers;

  Verdict verdictOf() const { return verdict.value_or(holds ? Verdict::Supports : Verdict::Contradicts); }
};

}  // namespace valo::studies
