// The verdict logic of `valo figures`' cost claims on synthetic timings whose answer is known: the
// same distribution is not distinguishable, a technique at half or twice the other's time is
// faster or slower, and the interval is the bootstrap's (it holds the true ratio, and it collapses
// where the times have no spread). No timing of valo is measured here.
#include <algorithm>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "app/studies/timing_verdict.hpp"

namespace valo::studies {
namespace {

// `n` frame times around `ms`, with the right-skewed noise of a shared machine (lognormal, 5 %).
std::vector<double> frames(double ms, int n, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::lognormal_distribution<double> noise(0.0, 0.05);
  std::vector<double> v(std::size_t(n), 0.0);
  for (double& x : v) x = ms * noise(random);
  return v;
}

TEST(TimingVerdict, MedianIsTheMiddleOfTheSortedTimes) {
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  std::vector<double> v = frames(10, 101, 7);
  const double m = median(v);
  std::sort(v.begin(), v.end());
  EXPECT_EQ(m, v[50]);
}

TEST(TimingVerdict, TheSameDistributionIsNotDistinguishable) {
  const RatioInterval r = medianRatio(frames(10, 15, 1), frames(10, 15, 2));
  EXPECT_LT(r.low, 1) << r.low << " .. " << r.high;
  EXPECT_GT(r.high, 1) << r.low << " .. " << r.high;
  EXPECT_EQ(costsLess(r), Verdict::NotDistinguishable);
}

TEST(TimingVerdict, HalfTheTimeSupportsTwiceContradicts) {
  const RatioInterval half = medianRatio(frames(5, 15, 3), frames(10, 15, 4));
  EXPECT_NEAR(half.ratio, 0.5, 0.05);
  EXPECT_LE(half.low, 0.5) << "the interval holds the true ratio";
  EXPECT_GE(half.high, 0.5);
  EXPECT_LT(half.high, 1);
  EXPECT_EQ(costsLess(half), Verdict::Supports);
  const RatioInterval twice = medianRatio(frames(20, 15, 5), frames(10, 15, 6));
  EXPECT_NEAR(twice.ratio, 2, 0.2);
  EXPECT_EQ(costsLess(twice), Verdict::Contradicts);
}

TEST(TimingVerdict, TheIntervalHoldsTheTrueRatioAsOftenAsItSays) {
  // 200 experiments of 15 alternated frames each at a true ratio of 0.9: a 95 % interval misses it
  // in about 5 % of them (the percentile bootstrap of a median from 15 samples is somewhat
  // narrow; 85 % coverage is the bound asked of it here).
  int holds = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const RatioInterval r = medianRatio(frames(9, 15, 1000 + 2 * k), frames(10, 15, 1001 + 2 * k), 1000, k);
    holds += r.low <= 0.9 && 0.9 <= r.high;
  }
  EXPECT_GE(holds, 170) << "of 200 intervals held the true ratio 0.9";
}

TEST(TimingVerdict, TimesWithoutSpreadGiveAPointInterval) {
  const RatioInterval r = medianRatio(std::vector<double>(9, 3.0), std::vector<double>(9, 4.0));
  EXPECT_EQ(r.ratio, 0.75);
  EXPECT_EQ(r.low, 0.75);
  EXPECT_EQ(r.high, 0.75);
}

TEST(TimingVerdict, RunsAlternateWithTheFirstRotated) {
  std::string order;
  const auto run = [&](char name) {
    return [&order, name] {
      order += name;
      return double(name);
    };
  };
  const auto times = alternatedTimes({run('a'), run('b'), run('c')}, 4);
  EXPECT_EQ(order, "abcbcacababc");
  ASSERT_EQ(times.size(), 3u);
  for (const auto& t : times) EXPECT_EQ(t.size(), 4u);
  EXPECT_EQ(times[1], std::vector<double>(4, double('b')));
}

}  // namespace
}  // namespace valo::studies
