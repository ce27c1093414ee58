#include "app/studies/timing_verdict.hpp"

#include <algorithm>
#include <random>

namespace valo::studies {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(mid), v.end());
  if (v.size() % 2) return v[mid];
  return 0.5 * (v[mid] + *std::max_element(v.begin(), v.begin() + std::ptrdiff_t(mid)));
}

RatioInterval medianRatio(const std::vector<double>& a, const std::vector<double>& b, int resamples,
                          std::uint64_t seed) {
  RatioInterval r;
  if (a.empty() || b.empty()) return r;
  r.ratio = median(a) / median(b);
  std::mt19937_64 random(seed);
  const auto resample = [&](const std::vector<double>& v) {
    std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
    std::vector<double> out(v.size());
    for (double& x : out) x = v[pick(random)];
    return median(std::move(out));
  };
  std::vector<double> ratios(std::size_t(std::max(resamples, 1)));
  for (double& x : ratios) x = resample(a) / resample(b);
  std::sort(ratios.begin(), ratios.end());
  const auto at = [&](double q) { return ratios[std::size_t(q * double(ratios.size() - 1) + 0.5)]; };
  r.low = at(0.025), r.high = at(0.975);
  return r;
}

RatioInterval medianInterval(const std::vector<double>& a, int resamples, std::uint64_t seed) {
  // The ratio of a's median to the median of a sample of ones: a's median, by the same resampling.
  return medianRatio(a, std::vector<double>(1, 1.0), resamples, seed);
}

Verdict withinBudget(const RatioInterval& median, double budgetMs) {
  return costsLess({median.ratio / budgetMs, median.low / budgetMs, median.high / budgetMs});
}

Verdict costsLess(const RatioInterval& r) {
  if (r.high < 1) return Verdict::Supports;
  if (r.low > 1) return Verdict::Contradicts;
  return Verdict::NotDistinguishable;
}

std::vector<std::vector<double>> alternatedTimes(const std::vector<std::function<double()>>& runs, int rounds) {
  std::vector<std::vector<double>> times(runs.size());
  for (int k = 0; k < rounds; ++k)
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::size_t run = (std::size_t(k) + i) % runs.size();
      times[run].push_back(runs[run]());
    }
  return times;
}

}  // namespace valo::studies
