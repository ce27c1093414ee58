// A suite's expectations (docs/gating.md, "Expectations"): each outcome against the soft
// backend's driver string, and bad expectations refused naming the key.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::Result;
using valo::test::valo;

const std::string kData = VALO_DATA_DIR;

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("expect-" + name); }

// The Phong sphere against the exact one (as writeSuite), with the suite's `expectations`.
fs::path writeExpectationSuite(const fs::path& dir, const std::string& gate, const std::string& expectations) {
  const fs::path file = dir / "expect.json";
  std::ofstream(file) << R"({"name": "expect", "frames": 1, "expectations": )" << expectations << R"(,
    "defaults": {"techniques": ["phong"], "against": ["exact"], "sizes": ["160x120"], "tessellations": [16],
                 "gates": {"exact": ")"
                      << gate << R"("}},
    "scenes": [{"scene": ")"
                      << kData << "/scenes/thesis-sphere.json\"}]}";
  return file;
}

std::string expectation(const std::string& when, const std::string& expect, const std::string& expires = "2999-12-31") {
  return R"([{"cases": "thesis-sphere.*", "when": ")" + when + R"(", "expect": ")" + expect +
         R"(", "note": "bug 42: the highlight is too small", "expires": ")" + expires + R"("}])";
}

TEST(Expectation, AnExpectedFailureIsKnownAndItsUnexpectedPassFails) {
  const fs::path dir = scratch("expect");
  const std::string failing = "interior.max<1e-12", passing = "interior.rmse<0.5";
  const std::string soft = "backend == soft && driver ~ valo soft || backend == gl";
  struct Run {
    std::string gate, when, expect, expires;
    int code;
    std::string status, says;
  };
  const Run runs[] = {
      // As expected: known, not failing; junit says skipped.
      {failing, soft, "fail", "2999-12-31", 0, "known-fail", "known failure: cases thesis-sphere.* when"},
      // Fixed: an unexpected pass fails until the expectation goes.
      {passing, soft, "fail", "2999-12-31", 1, "fail", "an unexpected pass: cases thesis-sphere.*"},
      // Another machine's expectation does not apply.
      {failing, "driver ~ NVIDIA", "fail", "2999-12-31", 1, "fail", "interior.max<1e-12 (value"},
      {failing, "platform != " + std::string("nowhere"), "random", "2999-12-31", 0, "known-fail", "expect random"},
      {passing, "platform != " + std::string("nowhere"), "random", "2999-12-31", 0, "pass", ""},
      // Expired: no longer applied, and failing until renewed.
      {failing, soft, "fail", "2020-01-01", 1, "fail", "expired: renew the date or remove it"},
      // A case that fails is not an expected error.
      {failing, soft, "error", "2999-12-31", 1, "fail", "interior.max<1e-12 (value"},
  };
  for (const Run& run : runs) {
    const fs::path out = dir / "out";
    const Result r =
        valo("suite " + writeExpectationSuite(dir, run.gate, expectation(run.when, run.expect, run.expires)).string() +
             " -o " + out.string());
    const std::string what = run.gate + " / " + run.when + " / " + run.expect + " / " + run.expires;
    EXPECT_EQ(r.code, run.code) << what << "\n" << r.out;
    const nlohmann::json results = readJson(out / "results.json");
    const nlohmann::json& c = results["cases"][0];
    EXPECT_EQ(c["status"], run.status) << what;
    EXPECT_NE(c.dump().find(run.says), std::string::npos) << what << "\n" << c.dump(1);
    EXPECT_EQ(results["summary"]["known_failures"], run.status == "known-fail" ? 1 : 0) << what;
    if (run.status == "known-fail") {
      EXPECT_NE(valo::test::readText(out / "junit.xml").find("<skipped message=\"known failure"), std::string::npos);
      const Result valid = valo::test::validateResults(out);
      EXPECT_EQ(valid.code, 0) << valid.out;
    }
  }
  EXPECT_EQ(readJson(dir / "out" / "results.json")["cases"][0]["realtime"]["driver"].get<std::string>().rfind(
                "valo soft (", 0),
            0u);
}

TEST(Expectation, ABadExpectationIsRefusedNamingIt) {
  const fs::path dir = scratch("expect-bad");
  const std::pair<std::string, std::string> bad[] = {
      {expectation("gpu == x", "fail"), "unknown key 'gpu'"},
      {expectation("backend = soft", "fail"), "expected KEY == VALUE"},
      {expectation("backend == ", "fail"), "no value"},
      {expectation("backend == soft", "pass"), "expectations[0].expect"},
      {expectation("backend == soft", "fail", "soon"), "expected a date YYYY-MM-DD"},
      {R"([{"expect": "fail", "expires": "2999-01-01"}])", "expectations[0]"},
  };
  for (const auto& [spec, message] : bad) {
    const Result r =
        valo("suite " + writeExpectationSuite(dir, "rmse<1", spec).string() + " -o " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << spec << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << spec << "\n" << r.out;
  }
}

}  // namespace
