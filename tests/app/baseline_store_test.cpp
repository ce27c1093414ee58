// The baseline store through valo suite and valo baseline, as a team uses them day to day: the
// first run fills the store (--baseline-update missing), later runs are judged against the
// records approved for their platform and driver, a regression fails naming the store's file,
// several approved records pass a case that matches any, the fallback chain finds a record
// approved for any machine, and a rejected frame fails when its pixels come back.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::Result;
using valo::test::valo;

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("store-" + name); }

// Phong shading of the thesis' sphere at two tessellations against the exact sphere: 2 cases.
fs::path writeSuite(const fs::path& dir) {
  const fs::path file = dir / "store.json";
  std::ofstream(file) << R"({"name": "store", "frames": 1,
    "defaults": {"techniques": ["phong"], "against": ["exact"], "sizes": ["96x72"], "tessellations": [8, 32],
                 "gates": {"exact": "interior.rmse<0.5"}},
    "scenes": [{"scene": ")"
                      << VALO_DATA_DIR << R"(/scenes/thesis-sphere.json"}]})";
  return file;
}

// The store's folder for a run's platform and a case's driver, by the rule docs/gating.md states:
// lowercase letters and digits, every other run of characters one '-'.
fs::path driverFolder(const fs::path& store, const nlohmann::json& results) {
  std::string slug;
  for (char ch : results["cases"][0]["realtime"]["driver"].get<std::string>()) {
    if (std::isalnum(static_cast<unsigned char>(ch)))
      slug += char(std::tolower(static_cast<unsigned char>(ch)));
    else if (!slug.empty() && slug.back() != '-')
      slug += '-';
  }
  while (!slug.empty() && slug.back() == '-') slug.pop_back();
  return store / results["valo"]["platform"].get<std::string>() / slug;
}

struct SuiteRun {
  Result result;
  nlohmann::json results;
};

SuiteRun suite(const fs::path& dir, const std::string& name, const std::string& args) {
  const fs::path out = dir / name;
  SuiteRun r{valo("suite " + writeSuite(dir).string() + " -o " + out.string() + " " + args), {}};
  if (fs::exists(out / "results.json")) r.results = readJson(out / "results.json");
  return r;
}

TEST(BaselineStore, TheFirstRunFillsItAndLaterRunsAreJudgedAgainstIt) {
  const fs::path dir = scratch("fill");
  const fs::path store = dir / "store";
  const SuiteRun first = suite(dir, "first", "--baseline " + store.string() + " --baseline-update missing");
  ASSERT_EQ(first.result.code, 0) << first.result.out;
  EXPECT_NE(first.result.out.find("approved 2 cases into the baseline store"), std::string::npos) << first.result.out;
  for (const auto& c : first.results["cases"]) EXPECT_EQ(c["baseline_status"], "new");
  const fs::path level = driverFolder(store, first.results);
  ASSERT_TRUE(fs::exists(level / "results.json")) << level;
  EXPECT_EQ(readJson(level / "results.json")["cases"].size(), 2u);

  // Judged against what was approved: the same metrics, no regression; --explain names the file.
  const SuiteRun second =
      suite(dir, "second", "--baseline " + store.string() + " --regress interior.rmse:0% --explain");
  ASSERT_EQ(second.result.code, 0) << second.result.out;
  for (const auto& c : second.results["cases"]) EXPECT_EQ(c["baseline_status"], "pass") << c["id"];
  EXPECT_NE(second.result.out.find("baseline thesis-sphere.phong.phong.soft.t8.96x72.vs-exact: " +
                                   (level / "results.json").string()),
            std::string::npos)
      << second.result.out;

  // An approved record better than the renderer now is: the case regressed, naming the metric.
  nlohmann::json edited = readJson(level / "results.json");
  for (auto& c : edited["cases"]) c["metrics"]["interior"]["rgb"]["rmse"] = 1e-9;
  std::ofstream(level / "results.json") << edited.dump();
  const SuiteRun third = suite(dir, "third", "--baseline " + store.string() + " --regress interior.rmse:5%");
  EXPECT_EQ(third.result.code, 1) << third.result.out;
  EXPECT_NE(third.result.out.find("regression interior.rmse:5%"), std::string::npos) << third.result.out;

  // Approving the run's own records beside the edited ones: a case passes against either.
  const Result kept = valo("baseline approve " + (dir / "second").string() + " --store " + store.string() +
                           " --keep-earlier --cases '*.t8.*'");
  ASSERT_EQ(kept.code, 0) << kept.out;
  EXPECT_EQ(readJson(level / "results.json")["cases"].size(), 3u);
  const SuiteRun fourth = suite(dir, "fourth", "--baseline " + store.string() + " --regress interior.rmse:5%");
  EXPECT_EQ(fourth.result.code, 1) << fourth.result.out;
  for (const auto& c : fourth.results["cases"])
    EXPECT_EQ(c["status"], c["id"].get<std::string>().find(".t8.") != std::string::npos ? "pass" : "fail") << c["id"];

  // --changed-only approves the case that still regressed, and only it.
  const Result changed =
      valo("baseline approve " + (dir / "fourth").string() + " --store " + store.string() + " --changed-only");
  ASSERT_EQ(changed.code, 0) << changed.out;
  EXPECT_NE(changed.out.find("approved 1 cases"), std::string::npos) << changed.out;
  EXPECT_EQ(suite(dir, "fifth", "--baseline " + store.string() + " --regress interior.rmse:5%").result.code, 0);
}

TEST(BaselineStore, ARecordApprovedForAnyMachineIsFoundThroughTheChain) {
  const fs::path dir = scratch("chain");
  const fs::path store = dir / "store";
  ASSERT_EQ(suite(dir, "run", "").result.code, 0);
  const Result any = valo("baseline approve " + (dir / "run").string() + " --store " + store.string() + " --level any");
  ASSERT_EQ(any.code, 0) << any.out;
  ASSERT_TRUE(fs::exists(store / "results.json"));
  const SuiteRun judged = suite(dir, "judged", "--baseline " + store.string() + " --explain");
  ASSERT_EQ(judged.result.code, 0) << judged.result.out;
  EXPECT_EQ(judged.results["cases"][0]["baseline_status"], "pass");
  EXPECT_NE(judged.result.out.find(": " + (store / "results.json").string() + " (platform "), std::string::npos)
      << judged.result.out;
}

TEST(BaselineStore, ARejectedFrameFailsWhenItsPixelsComeBack) {
  const fs::path dir = scratch("reject");
  const fs::path store = dir / "store";
  ASSERT_EQ(suite(dir, "run", "").result.code, 0);
  const Result noNote = valo("baseline reject " + (dir / "run").string() + " --store " + store.string());
  EXPECT_EQ(noNote.code, 2) << noNote.out;
  const Result rejected = valo("baseline reject " + (dir / "run").string() + " --store " + store.string() +
                               " --cases '*.t32.*' --note 'the highlight is missing'");
  ASSERT_EQ(rejected.code, 0) << rejected.out;
  const SuiteRun again = suite(dir, "again", "--baseline " + store.string());
  EXPECT_EQ(again.result.code, 1) << again.result.out;
  for (const auto& c : again.results["cases"]) {
    const bool t32 = c["id"].get<std::string>().find(".t32.") != std::string::npos;
    EXPECT_EQ(c["status"], t32 ? "fail" : "pass") << c["id"];
    if (t32) {
      EXPECT_NE(c["failures"].dump().find("the highlight is missing"), std::string::npos) << c["failures"];
    }
  }
  const Result valid = valo::test::validateResults(dir / "again");
  EXPECT_EQ(valid.code, 0) << valid.out;
}

TEST(BaselineStore, BadUseIsRefusedNamingIt) {
  const fs::path dir = scratch("bad");
  const SuiteRun noStore = suite(dir, "a", "--baseline-update missing");
  EXPECT_EQ(noStore.result.code, 2) << noStore.result.out;
  EXPECT_NE(noStore.result.out.find("--baseline-update needs --baseline STORE"), std::string::npos);
  ASSERT_EQ(suite(dir, "run", "").result.code, 0);
  const Result none =
      valo("baseline approve " + (dir / "run").string() + " --store " + (dir / "s").string() + " --cases 'nothing*'");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("--cases nothing*: no case of the run matches"), std::string::npos) << none.out;
}

}  // namespace
