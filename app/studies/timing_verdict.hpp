#pragma once
// Whether one technique costs less than another, from frame times measured in alternation: the
// ratio of their medians with a bootstrap 95 % interval (Efron and Tibshirani, "An Introduction
// to the Bootstrap", 1993, ch. 13: the percentile interval), and the verdict it allows. A ratio
// whose interval holds 1 is "not distinguishable": the machine's noise is as large as the effect.
#include <cstdint>
#include <functional>
#include <vector>

#include "scene/enum_names.hpp"

namespace valo::studies {

// NotApplicable: a claim the scene cannot test (app/studies/claim.hpp), never a timing's verdict.
enum class Verdict { Supports, Contradicts, NotDistinguishable, NotApplicable };
inline constexpr scene::EnumNames<Verdict, 4> kVerdictNames{{{Verdict::Supports, "supports"},
                                                             {Verdict::Contradicts, "contradicts"},
                                                             {Verdict::NotDistinguishable, "not distinguishable"},
                                                             {Verdict::NotApplicable, "not applicable"}}};

struct RatioInterval {
  double ratio = 0;          // median(a) / median(b)
  double low = 0, high = 0;  // its bootstrap 95 % percentile interval
};

double median(std::vector<double> v);

// median(a) / median(b), each sample resampled with replacement `resamples` times (a fixed seed:
// the same times give the same interval).
RatioInterval medianRatio(const std::vector<double>& a, const std::vector<double>& b, int resamples = 4000,
                          std::uint64_t seed = 1);

// The claim "a costs less than b" (a ratio a / b): supported when the whole interval lies below 1,
// contradicted when it lies above, not distinguishable when it holds 1.
Verdict costsLess(const RatioInterval& r);

// One sample's median and its bootstrap 95 % percentile interval (RatioInterval's fields: the
// ratio is the median itself).
RatioInterval medianInterval(const std::vector<double>& a, int resamples = 4000, std::uint64_t seed = 1);

// The claim "it takes at most `budgetMs`": supported when the whole interval lies below, and so on.
Verdict withinBudget(const RatioInterval& median, double budgetMs);

// Each of `runs` (one returns one frame's time) `rounds` times, in alternation: round k runs them
// in order, starting from the k-th, so that none always follows the same one or runs first while
// the machine warms. Returns each run's times.
std::vector<std::vector<double>> alternatedTimes(const std::vector<std::function<double()>>& runs, int rounds);

}  // namespace valo::studies
