// Gate expressions: parsing, the errors that point at a term, and NaN never passing.
#include <gtest/gtest.h>

#include "compare/gate.hpp"
#include "scene/error.hpp"

namespace valo::compare {
namespace {

Metrics metrics(double rmse, double max, std::size_t nonfinite = 0) {
  Metrics m;
  MaskMetrics& all = m[int(Mask::All)];
  all.nonfinitePixels = nonfinite;
  all.channels[kPooled].rmse = rmse;
  all.channels[kPooled].max = max;
  all.channels[kPooled].over = {{0.01, 3, 0.25}};
  all.channels[int(Channel::Y)].rmse = rmse / 2;
  all.flip = FlipStats{0.04, 0.5};
  all.ssim.mean = 0.97;
  m[int(Mask::Interior)].channels[kPooled].max = 1e-4;
  m[int(Mask::Interior)].channels[kPooled].rmse = 1e-6;
  return m;
}

TEST(Gate, ParsesTheIssuesExample) {
  const auto terms = parseGate("interior.max<2e-4,interior.rmse<1e-5,flip.mean<0.05,over(0.01).fraction<0.001");
  ASSERT_EQ(terms.size(), 4u);
  EXPECT_EQ(terms[0].mask, Mask::Interior);
  EXPECT_EQ(terms[0].channel, kPooled);
  EXPECT_EQ(terms[0].metric, GateMetric::Max);
  EXPECT_EQ(terms[0].bound, 2e-4);
  EXPECT_EQ(terms[2].mask, Mask::All);
  EXPECT_EQ(terms[2].metric, GateMetric::Flip);
  EXPECT_EQ(terms[2].statistic, GateStatistic::Mean);
  EXPECT_EQ(terms[3].metric, GateMetric::Over);
  EXPECT_EQ(terms[3].statistic, GateStatistic::Fraction);
  EXPECT_EQ(terms[3].threshold, 0.01);
  EXPECT_EQ(overThresholds(terms), std::vector<double>{0.01});
}

TEST(Gate, EvaluatesEveryTermAndNamesTheFailingOnes) {
  const auto results = evaluateGate(
      parseGate("interior.max<2e-4,rmse<=0.001,flip.mean<0.05,over(0.01).fraction<0.001,ssim>=0.99,y.rmse<1"),
      metrics(0.002, 0.3));
  ASSERT_EQ(results.size(), 6u);
  EXPECT_TRUE(results[0].pass);
  EXPECT_FALSE(results[1].pass);
  EXPECT_NE(results[1].reason.find("0.002"), std::string::npos) << results[1].reason;
  EXPECT_TRUE(results[2].pass);
  EXPECT_FALSE(results[3].pass);
  EXPECT_EQ(*results[3].value, 0.25);
  EXPECT_FALSE(results[4].pass);
  EXPECT_TRUE(results[5].pass);
}

TEST(Gate, AValueTheMetricsLackFailsAndSaysSo) {
  // over(0.02) was not computed, and the interior has no FLIP statistics.
  for (const char* term : {"over(0.02).count<10", "interior.flip.mean<1"}) {
    const auto r = evaluateGate(parseGate(term), metrics(0.1, 0.2));
    EXPECT_FALSE(r[0].pass) << term;
    EXPECT_FALSE(r[0].value.has_value()) << term;
    EXPECT_EQ(r[0].reason, "no such value in the comparison") << term;
  }
  EXPECT_EQ(*evaluateGate(parseGate("over(0.01).count<10"), metrics(0.1, 0.2))[0].value, 3.0);
}

TEST(Gate, NaNNeverPasses) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* term : {"max<1", "max>1", "max<=1", "max>=1"}) {
    const auto r = evaluateGate(parseGate(term), metrics(0.1, nan));
    EXPECT_FALSE(r[0].pass) << term;
    EXPECT_NE(r[0].reason.find("NaN"), std::string::npos) << r[0].reason;
  }
  // A finite value on a mask holding a non-finite pixel fails too.
  const auto r = evaluateGate(parseGate("rmse<1"), metrics(0.1, 0.2, 1));
  EXPECT_FALSE(r[0].pass);
  EXPECT_NE(r[0].reason.find("NaN or Inf"), std::string::npos) << r[0].reason;
  // Infinity compares as a number.
  EXPECT_FALSE(evaluateGate(parseGate("max<1e30"), metrics(0.1, INFINITY))[0].pass);
}

TEST(Gate, TyposAreReportedWithTheTerm) {
  auto message = [](const std::string& gate) {
    try {
      parseGate(gate);
    } catch (const scene::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("interior.mxa<2e-4").find("gate term 'interior.mxa<2e-4': unknown metric 'mxa'"), std::string::npos)
      << message("interior.mxa<2e-4");
  EXPECT_NE(message("interior.max<2e-4x").find("'2e-4x' is not a finite number"), std::string::npos);
  EXPECT_NE(message("interior.max").find("no comparison"), std::string::npos);
  EXPECT_NE(message("over(abc).fraction<1").find("over(T) needs a finite threshold"), std::string::npos);
  EXPECT_NE(message("max<1e-400").find("'1e-400' is outside double's range"), std::string::npos)
      << message("max<1e-400");
  EXPECT_NE(message("max<1e400").find("'1e400' is outside double's range"), std::string::npos);
  EXPECT_NE(message("").find("empty term"), std::string::npos);
  EXPECT_NE(message("flip.median<1").find("unknown statistic 'median' of flip"), std::string::npos);
  EXPECT_NE(message("r.flip<1").find("not per channel"), std::string::npos);
  EXPECT_NE(message("max<1,,rmse<1").find("empty term"), std::string::npos);
  EXPECT_NE(message("max<nan").find("not a finite number"), std::string::npos);
}

TEST(Gate, JsonNumbersRoundTripNonFiniteValues) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  for (double v : {1.5, 0.0, inf, -inf}) EXPECT_EQ(*numberFromJson(jsonNumber(v)), v);
  EXPECT_TRUE(std::isnan(*numberFromJson(jsonNumber(std::numeric_limits<double>::quiet_NaN()))));
  EXPECT_FALSE(numberFromJson(nlohmann::json("text")).has_value());
}

}  // namespace
}  // namespace valo::compare
