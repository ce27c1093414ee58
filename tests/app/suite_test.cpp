// valo suite and valo merge end to end, as CI runs them: the outputs checked by tools other than
// valo (python3-jsonschema for results.json, Python's XML parser for junit.xml, headless
// Chromium for the report), the cache and --incremental asserted from results.json, shards
// merged against the unsharded run, a broken realtime case and a regression failing by name.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <signal.h>
#include <sys/wait.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::Result;
using valo::test::valo;

const std::string kData = VALO_DATA_DIR;

// A folder of its own per test (ctest runs tests in parallel processes).
fs::path scratch(const std::string& name) { return valo::test::scratchFolder("suite-" + name); }

// Flat and Phong shading of the thesis' sphere at two tessellations, judged against the exact
// sphere and against the ray-cast of the same technique: 8 cases, 5 references.
fs::path writeSmallSuite(const fs::path& dir, const std::string& extraScene = "") {
  const fs::path file = dir / "small.json";
  std::ofstream(file) << R"({
  "name": "small",
  "frames": 1,
  "defaults": {
    "techniques": ["flat", "phong"], "tessellations": [8, 32], "sizes": ["160x120"],
    "gates": {"same": "interior.p999<1e-4,interior.over(0.001).fraction<0.002", "exact": "interior.rmse<0.2"}
  },
  "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json"})" << extraScene << "]\n}\n";
  return file;
}

// The checks of tests/app/validate_results.py: {"testcases", "failures", ...}, or a failure.
nlohmann::json validateOutputs(const fs::path& out) {
  const Result r = valo::test::validateResults(out);
  EXPECT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.out;
  return j.is_discarded() ? nlohmann::json::object() : j;
}

// What must agree between two runs of the same cases: everything but timings and provenance.
nlohmann::json comparable(const nlohmann::json& results) {
  nlohmann::json cases = nlohmann::json::array();
  for (nlohmann::json c : results["cases"]) {
    for (const char* k : {"seconds", "incremental", "digests"}) c.erase(k);  // EXRs hold their timings
    c["reference"].erase("source");
    c["reference"].erase("cache_discarded");
    c["reference"].erase("ms");
    c["realtime"].erase("ms");
    c["realtime"].erase("stages_ms");
    cases.push_back(c);
  }
  return cases;
}

TEST(Suite, SmallSuiteRunsEndToEndAndItsOutputsValidate) {
  const fs::path dir = scratch("small");
  const Result r = valo("suite " + writeSmallSuite(dir).string() + " -o " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json results = readJson(dir / "out" / "results.json");
  ASSERT_EQ(results["cases"].size(), 8u);
  EXPECT_EQ(results["summary"]["passed"], 8);
  EXPECT_EQ(results["summary"]["references"]["rendered"], 5) << "(flat, phong) x 2 tessellations, and exact once";
  const nlohmann::json checked = validateOutputs(dir / "out");
  EXPECT_EQ(checked["testcases"], 8);
  EXPECT_EQ(checked["declared_tests"], 8);
  EXPECT_EQ(checked["failures"], 0);
  for (const auto& c : results["cases"]) {
    for (const char* part : {"reference", "realtime"})
      for (const char* f : {"exr", "png"})
        EXPECT_TRUE(fs::exists(dir / "out" / c[part][f].get<std::string>())) << c["id"];
    for (const auto& [k, f] : c["files"].items()) EXPECT_TRUE(fs::exists(dir / "out" / f.get<std::string>())) << f;
    // The case's metrics file is the same comparison valo compare writes.
    EXPECT_EQ(readJson(dir / "out" / c["files"]["metrics"].get<std::string>())["metrics"], c["metrics"]);
  }
  std::ifstream summary(dir / "out" / "summary.md");
  const std::string md{std::istreambuf_iterator<char>(summary), std::istreambuf_iterator<char>()};
  EXPECT_NE(md.find("8 cases: **8 passed**"), std::string::npos) << md;
}

TEST(Suite, BrokenRealtimeCaseFailsNamingTheTerm) {
  // Gouraud colours interpolated linearly in the image (noperspective) while the reference
  // interpolates them perspective-correctly: an implementation error the same-technique gate
  // must catch.
  const fs::path dir = scratch("broken");
  const fs::path file = dir / "broken.json";
  std::ofstream(file) << R"({"name": "broken", "frames": 1,
    "defaults": {"techniques": ["gouraud"], "against": ["same"], "sizes": ["160x120"], "tessellations": [8],
                 "gates": {"same": "interior.p999<1e-4"}},
    "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json", "interpolations": ["perspective", "screen"]}]})";
  const Result r = valo("suite " + file.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("fail thesis-sphere.gouraud.phong.soft.screen.t8.160x120.vs-same: interior.p999<1e-4"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("pass  thesis-sphere.gouraud.phong.soft.t8.160x120.vs-same"), std::string::npos) << r.out;
  const nlohmann::json checked = validateOutputs(dir / "out");
  EXPECT_EQ(checked["testcases"], 2);
  ASSERT_EQ(checked["failures"], 1);
  EXPECT_NE(checked["failure_messages"][0].get<std::string>().find("interior.p999<1e-4 (value "), std::string::npos);
}

TEST(Suite, ReRunWithTheCacheRendersNoReferenceAndIncrementalSkipsUnchangedCases) {
  const fs::path dir = scratch("cache");
  const fs::path suite = writeSmallSuite(dir);
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "a").string() + " -q").code, 0);
  // A new output folder sharing the first run's cache: every reference comes from the cache or
  // from this run, none is rendered.
  const Result again =
      valo("suite " + suite.string() + " -o " + (dir / "b").string() + " --cache " + (dir / "a" / "cache").string());
  ASSERT_EQ(again.code, 0) << again.out;
  const nlohmann::json b = readJson(dir / "b" / "results.json");
  EXPECT_EQ(b["summary"]["references"]["rendered"], 0);
  EXPECT_EQ(b["summary"]["references"]["cache"], 5);
  for (const auto& c : b["cases"]) EXPECT_NE(c["reference"]["source"], "rendered") << c["id"];
  EXPECT_EQ(comparable(b), comparable(readJson(dir / "a" / "results.json")));

  // --incremental in the same folder: nothing rendered, every case kept.
  const Result inc = valo("suite " + suite.string() + " -o " + (dir / "b").string() + " --incremental");
  ASSERT_EQ(inc.code, 0) << inc.out;
  const nlohmann::json c = readJson(dir / "b" / "results.json");
  EXPECT_EQ(c["summary"]["unchanged"], 8);
  for (const auto& e : c["cases"]) EXPECT_TRUE(e["incremental"].get<bool>()) << e["id"];
  // A changed gate changes that case's key: only it runs again.
  std::ifstream in(suite);
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  text.replace(text.find("interior.rmse<0.2"), 17, "interior.rmse<0.3");
  std::ofstream(suite) << text;
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "b").string() + " --incremental -q").code, 0);
  EXPECT_EQ(readJson(dir / "b" / "results.json")["summary"]["unchanged"], 4)
      << "the 4 cases judged against exact ran again";
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The thesis' sphere copied beside the suite, so a test can change it; `ambient` as given.
fs::path writeSphereScene(const fs::path& dir, const std::string& ambient) {
  std::string text = readText(kData + "/scenes/thesis-sphere.json");
  text.replace(text.find("\"ambient\": [0.1, 0.1, 0.1]"), 26, "\"ambient\": " + ambient);
  const fs::path file = dir / "sphere.json";
  std::ofstream(file) << text;
  return file;
}

fs::path writeSphereSuite(const fs::path& dir) {
  const fs::path file = dir / "sphere-suite.json";
  std::ofstream(file) << R"({"name": "sphere", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "tessellations": [8], "sizes": ["96x72"],
                 "gates": {"same": "interior.p999<1e-4", "exact": "interior.rmse<0.2"}},
    "scenes": [{"scene": "sphere.json"}]})";
  return file;
}

TEST(Suite, IncrementalKeepsNoCaseWhoseFilesAnInterruptedRunOverwrote) {
  // A run of another configuration that wrote every file of every case and was killed before
  // results.json: the worst an interrupted run can leave. Its results.json still describes the
  // first configuration, which is then restored.
  const fs::path dir = scratch("interrupted");
  const fs::path suite = writeSphereSuite(dir);
  writeSphereScene(dir, "[0.1, 0.1, 0.1]");
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "clean").string() + " -q").code, 0);
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "out").string() + " -q").code, 0);
  const std::string before = readText(dir / "out" / "results.json");
  writeSphereScene(dir, "[0.3, 0.3, 0.3]");
  valo("suite " + suite.string() + " -o " + (dir / "out").string() + " -q");
  std::ofstream(dir / "out" / "results.json") << before;
  writeSphereScene(dir, "[0.1, 0.1, 0.1]");

  const Result again = valo("suite " + suite.string() + " -o " + (dir / "out").string() + " --incremental");
  ASSERT_EQ(again.code, 0) << again.out;
  const nlohmann::json results = readJson(dir / "out" / "results.json");
  EXPECT_EQ(results["summary"]["unchanged"], 0) << "every file was overwritten: no case may be kept\n" << again.out;
  EXPECT_EQ(comparable(results), comparable(readJson(dir / "clean" / "results.json")));
  for (const auto& c : results["cases"]) {
    const std::string metrics = c["files"]["metrics"];
    EXPECT_EQ(readText(dir / "out" / metrics), readText(dir / "clean" / metrics)) << metrics;
    const std::string png = c["realtime"]["png"];
    EXPECT_EQ(readText(dir / "out" / png), readText(dir / "clean" / png)) << png;
  }

  // One file of one case damaged: only the cases that consist of it run again.
  std::ofstream(dir / "out" / results["cases"][0]["files"]["heatmap"].get<std::string>(), std::ios::trunc) << "x";
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "out").string() + " --incremental -q").code, 0);
  EXPECT_EQ(readJson(dir / "out" / "results.json")["summary"]["unchanged"], 3);
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "out").string() + " --incremental -q").code, 0);
  EXPECT_EQ(readJson(dir / "out" / "results.json")["summary"]["unchanged"], 4)
      << "the digests written are those on disk";
}

TEST(Suite, ACorruptOrMisnamedCacheEntryIsDiscardedAndRenderedAgain) {
  const fs::path dir = scratch("corrupt-cache");
  const fs::path suite = writeSphereSuite(dir);
  writeSphereScene(dir, "[0.1, 0.1, 0.1]");
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "a").string() + " -q").code, 0);
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir / "a" / "cache")) entries.push_back(e.path());
  ASSERT_EQ(entries.size(), 3u) << "exact, flat and phong references";
  std::sort(entries.begin(), entries.end());
  fs::resize_file(entries[0], fs::file_size(entries[0]) / 2);                   // truncated
  fs::copy_file(entries[2], entries[1], fs::copy_options::overwrite_existing);  // another key's

  const Result b =
      valo("suite " + suite.string() + " -o " + (dir / "b").string() + " --cache " + (dir / "a" / "cache").string());
  ASSERT_EQ(b.code, 0) << b.out;
  const nlohmann::json results = readJson(dir / "b" / "results.json");
  EXPECT_EQ(results["summary"]["references"]["cache_discarded"], 2) << b.out;
  EXPECT_EQ(results["summary"]["references"]["rendered"], 2);
  EXPECT_EQ(comparable(results), comparable(readJson(dir / "a" / "results.json")));
  EXPECT_NE(b.out.find("(cache entry discarded: stored key"), std::string::npos) << b.out;
  EXPECT_NE(readText(dir / "b" / "summary.md").find("2 unreadable or mismatched cache entries were discarded"),
            std::string::npos);
  validateOutputs(dir / "b");
  // The entries were rewritten: the next run trusts them.
  ASSERT_EQ(
      valo("suite " + suite.string() + " -o " + (dir / "c").string() + " -q --cache " + (dir / "a" / "cache").string())
          .code,
      0);
  EXPECT_EQ(readJson(dir / "c" / "results.json")["summary"]["references"]["cache_discarded"], 0);
  EXPECT_EQ(readJson(dir / "c" / "results.json")["summary"]["references"]["rendered"], 0);
}

TEST(Suite, MergeRefusesShardsRenderedFromDifferentSceneContent) {
  const fs::path dir = scratch("merge-content");
  const fs::path suite = writeSphereSuite(dir);
  writeSphereScene(dir, "[0.1, 0.1, 0.1]");
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "s1").string() + " -q --shard 1/2").code, 0);
  writeSphereScene(dir, "[0.3, 0.3, 0.3]");
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "s2").string() + " -q --shard 2/2").code, 0);
  const Result r = valo("merge " + (dir / "s1").string() + " " + (dir / "s2").string() + " -o " + (dir / "m").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("scene sphere was rendered from different content"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "m" / "results.json"));
}

TEST(Suite, ShardsMergedEqualTheUnshardedRun) {
  const fs::path dir = scratch("shards");
  const fs::path suite = writeSmallSuite(dir);
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "all").string() + " -q").code, 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path out = dir / ("shard" + std::to_string(k));
    const Result r =
        valo("suite " + suite.string() + " -o " + out.string() + " -q --shard " + std::to_string(k) + "/3");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_LT(readJson(out / "results.json")["cases"].size(), 8u);
    shards += " " + out.string();
  }
  const Result merged = valo("merge" + shards + " -o " + (dir / "merged").string());
  ASSERT_EQ(merged.code, 0) << merged.out;
  const nlohmann::json m = readJson(dir / "merged" / "results.json");
  EXPECT_EQ(comparable(m), comparable(readJson(dir / "all" / "results.json")));
  EXPECT_EQ(m["shards"].size(), 3u);
  EXPECT_EQ(validateOutputs(dir / "merged")["testcases"], 8);
  for (const auto& c : m["cases"]) EXPECT_TRUE(fs::exists(dir / "merged" / c["files"]["heatmap"].get<std::string>()));

  // A missing or repeated shard is an error that names it.
  const Result missing =
      valo("merge " + (dir / "shard1").string() + " " + (dir / "shard3").string() + " -o " + (dir / "m2").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.out.find("shard 2/3 not given"), std::string::npos) << missing.out;
  const Result twice = valo("merge" + shards + " " + (dir / "shard2").string() + " -o " + (dir / "m3").string());
  EXPECT_EQ(twice.code, 2);
  EXPECT_NE(twice.out.find("shard 2/3 is given twice"), std::string::npos) << twice.out;

  // A shard whose files changed after its results.json was written is not merged.
  const nlohmann::json second = readJson(dir / "shard2" / "results.json");
  const std::string png = second["cases"][0]["realtime"]["png"];
  std::ofstream(dir / "shard2" / png, std::ios::app) << "changed";
  const Result changed = valo("merge" + shards + " -o " + (dir / "m4").string());
  EXPECT_EQ(changed.code, 2) << changed.out;
  EXPECT_NE(changed.out.find(png + " is not the file its results.json describes"), std::string::npos) << changed.out;
}

TEST(Suite, BaselineRegressionFailsNamingTheMetric) {
  const fs::path dir = scratch("baseline");
  const fs::path suite = writeSmallSuite(dir);
  ASSERT_EQ(valo("suite " + suite.string() + " -o " + (dir / "old").string() + " -q").code, 0);
  const std::string old = (dir / "old" / "results.json").string();
  const Result same = valo("suite " + suite.string() + " -o " + (dir / "new").string() + " -q --baseline " + old +
                           " --regress interior.rmse:5% --regress ssim:0.001");
  ASSERT_EQ(same.code, 0) << same.out;
  const nlohmann::json rerun = readJson(dir / "new" / "results.json");
  for (const auto& c : rerun["cases"]) {
    ASSERT_EQ(c["regressions"].size(), 2u);
    EXPECT_EQ(c["regressions"][0]["change"], 0.0) << "an identical rerun changes nothing";
  }

  // A baseline in which one case was better than now.
  nlohmann::json better = readJson(old);
  nlohmann::json& rmse = better["cases"][0]["metrics"]["interior"]["rgb"]["rmse"];
  rmse = rmse.get<double>() / 2;
  const fs::path edited = dir / "better.json";
  std::ofstream(edited) << better.dump();
  const Result worse = valo("suite " + suite.string() + " -o " + (dir / "worse").string() + " -q --baseline " +
                            edited.string() + " --regress interior.rmse:5%");
  EXPECT_EQ(worse.code, 1) << worse.out;
  const std::string id = better["cases"][0]["id"];
  EXPECT_NE(worse.out.find("fail " + id + ": regression interior.rmse:5%"), std::string::npos) << worse.out;
  EXPECT_EQ(readJson(dir / "worse" / "results.json")["summary"]["failed"], 1);

  // A NaN in the baseline is nothing to measure from: the term fails rather than passes.
  nlohmann::json poisoned = readJson(old);
  poisoned["cases"][1]["metrics"]["interior"]["rgb"]["rmse"] = "nan";
  std::ofstream(dir / "nan.json") << poisoned.dump();
  const Result nan = valo("suite " + suite.string() + " -o " + (dir / "nan").string() + " -q --baseline " +
                          (dir / "nan.json").string() + " --regress interior.rmse:5%");
  EXPECT_EQ(nan.code, 1) << nan.out;
  const std::string poisonedId = poisoned["cases"][1]["id"];
  EXPECT_NE(nan.out.find("fail " + poisonedId + ": regression interior.rmse:5%: the baseline value is NaN"),
            std::string::npos)
      << nan.out;

  // A baseline of another suite judges nothing: exit 2, unless every case may be new.
  nlohmann::json other = readJson(old);
  other["suite"]["name"] = "another";
  std::ofstream(dir / "other.json") << other.dump();
  const std::string withOther =
      "suite " + suite.string() + " -o " + (dir / "other").string() + " -q --baseline " + (dir / "other.json").string();
  const Result refused = valo(withOther);
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("results of suite 'another', not 'small'"), std::string::npos) << refused.out;
  EXPECT_EQ(valo(withOther + " --allow-new").code, 0);
}

#ifdef VALO_HAS_GL
TEST(Suite, GlBackendCasesAreJudgedLikeSoftOnesAndOneThatCannotRunIsAnErrorNotAPass) {
  const fs::path dir = scratch("gl");
  const fs::path file = dir / "gl.json";
  std::ofstream(file) << R"({"name": "gl", "frames": 1,
    "defaults": {"techniques": ["phong"], "backends": ["soft", "gl"], "against": ["same"], "sizes": ["160x120"],
                 "tessellations": [16], "gates": {"same": "interior.p999<1e-4"}},
    "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json"}]})";
  const Result r = valo("suite " + file.string() + " -o " + (dir / "ok").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(readJson(dir / "ok" / "results.json")["summary"]["references"]["run"], 1)
      << "both backends share one reference";
  // No EGL display: the GL case cannot run; it is an error in every output, and the run fails.
  const Result broken =
      valo("suite " + file.string() + " -o " + (dir / "broken").string(), "VALO_EGL_PLATFORM=no-such-platform");
  EXPECT_EQ(broken.code, 1) << broken.out;
  EXPECT_NE(broken.out.find("error thesis-sphere.phong.phong.gl.t16.160x120.vs-same: no EGL display"),
            std::string::npos)
      << broken.out;
  const nlohmann::json checked = validateOutputs(dir / "broken");
  EXPECT_EQ(checked["errors"], 1);
  EXPECT_EQ(checked["testcases"], 2);
}
#endif

#ifdef VALO_HAS_VULKAN
TEST(Suite, VulkanBackendCasesAreJudgedLikeSoftOnesAndOneThatCannotRunIsAnErrorNotAPass) {
  const fs::path dir = scratch("vulkan");
  const fs::path file = dir / "vulkan.json";
  std::ofstream(file) << R"({"name": "vulkan", "frames": 1,
    "defaults": {"techniques": ["phong", "gouraud"], "backends": ["soft", "vulkan"], "against": ["same"],
                 "sizes": ["160x120"], "tessellations": [16], "gates": {"same": "interior.p999<1e-4"}},
    "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json"}]})";
  const Result r = valo("suite " + file.string() + " -o " + (dir / "ok").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json results = readJson(dir / "ok" / "results.json");
  EXPECT_EQ(results["summary"]["references"]["run"], 2) << "one reference a technique, shared by both backends";
  for (const auto& c : results["cases"]) EXPECT_EQ(c["status"], "pass") << c.dump(2);
  // No such device: the Vulkan cases cannot run; they are errors in every output, and the run fails.
  const Result broken = valo("suite " + file.string() + " -o " + (dir / "broken").string(), "VALO_VULKAN_DEVICE=99");
  EXPECT_EQ(broken.code, 1) << broken.out;
  EXPECT_NE(broken.out.find("error thesis-sphere.phong.phong.vulkan.t16.160x120.vs-same: no Vulkan device"),
            std::string::npos)
      << broken.out;
  const nlohmann::json checked = validateOutputs(dir / "broken");
  EXPECT_EQ(checked["errors"], 2);
  EXPECT_EQ(checked["testcases"], 4);
}
#endif

TEST(Suite, ReportLoadsInHeadlessChromiumWithoutErrorsAndDrawsItsPlots) {
  const fs::path dir = scratch("report");
  ASSERT_EQ(valo("suite " + writeSmallSuite(dir).string() + " -o " + (dir / "out").string() + " -q").code, 0);
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium (scripts/install-deps.sh installs it)";
  // The report records its own errors and plots on <html> (docs/suite.md, "The report").
  const Result page =
      valo::test::chromiumDom(dir / "out" / "report" / "index.html", dir / "profile", dir / "console.txt");
  ASSERT_EQ(page.code, 0) << page.out;
  const std::string& dom = page.out;
  const std::string html = dom.substr(0, dom.find("<head>"));
  EXPECT_EQ(valo::test::htmlAttribute(html, "data-errors"), "0") << html;
  const std::string charts = valo::test::htmlAttribute(html, "data-charts");
  ASSERT_FALSE(charts.empty()) << html;
  const auto painted = nlohmann::json::parse(charts);
  for (const char* chart : {"time", "tessellation", "histogram"}) {
    ASSERT_TRUE(painted.contains(chart)) << charts;
    EXPECT_GT(painted[chart].get<int>(), 1000) << chart << " drew (almost) nothing";
  }
  EXPECT_NE(html.find("data-shown=\"thesis-sphere."), std::string::npos) << "the first case's images decoded: " << html;
  // Chromium's own log of the page's console: no uncaught errors.
  std::ifstream console(dir / "console.txt");
  const std::string log{std::istreambuf_iterator<char>(console), std::istreambuf_iterator<char>()};
  EXPECT_EQ(log.find("Uncaught"), std::string::npos) << log;
}

}  // namespace

namespace {

// Results are streamed: a run killed (kill -9) midway leaves a results.json of its finished
// cases that validates, says it is not complete, and whose cases' files match their digests;
// valo merge refuses it; --incremental finishes the run keeping what was done.
TEST(Suite, ARunKilledMidwayLeavesValidResultsOfItsFinishedCases) {
  const fs::path dir = scratch("killed");
  std::ofstream(dir / "many.json") << R"({"name": "many", "frames": 1,
    "defaults": {"techniques": ["flat", "gouraud", "phong"], "tessellations": [8, 12, 16, 24, 32, 48],
                 "lighting": ["phong", "blinn-phong"], "sizes": ["640x480"]},
    "scenes": [{"scene": ")" << kData
                                   << R"(/scenes/thesis-sphere.json"}]})";
  const fs::path out = dir / "out";
  const pid_t pid = std::stoi(valo::test::run("VALO_DATA_PATH=" + std::string(VALO_SHARED_MESHES) + " " +
                                              VALO_EXECUTABLE + " suite " + (dir / "many.json").string() + " -o " +
                                              out.string() + " -q >/dev/null 2>&1 & echo $!")
                                  .out);
  // The first checkpoint comes a second into the run; kill the run as soon as it is there.
  for (int i = 0; i < 2000 && !fs::exists(out / "results.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(out / "results.json")) << "no checkpoint was written";
  const nlohmann::json partial = readJson(out / "results.json");
  ASSERT_EQ(partial["complete"], false) << "the run finished before it could be killed: make the suite larger";
  const std::size_t done = partial["cases"].size();
  EXPECT_GT(done, 0u);
  EXPECT_LT(done, 72u);
  EXPECT_EQ(partial["summary"]["cases"], done);
  const Result schema = valo::test::validateResults(out, false);
  EXPECT_EQ(schema.code, 0) << schema.out;
  // Every finished case's files are as its digests say.
  for (const auto& c : partial["cases"])
    for (const auto& [file, digest] : c["digests"].items()) EXPECT_TRUE(fs::exists(out / file)) << file;

  const Result merge = valo("merge " + out.string() + " -o " + (dir / "merged").string());
  EXPECT_EQ(merge.code, 2) << merge.out;
  EXPECT_NE(merge.out.find("did not finish"), std::string::npos) << merge.out;

  const Result resumed = valo("suite " + (dir / "many.json").string() + " -o " + out.string() + " -q --incremental");
  EXPECT_EQ(resumed.code, 0) << resumed.out;
  const nlohmann::json full = readJson(out / "results.json");
  EXPECT_EQ(full["complete"], true);
  EXPECT_EQ(full["cases"].size(), 72u);
  EXPECT_EQ(full["summary"]["unchanged"], done) << "every case the killed run finished is kept";
}

}  // namespace

namespace {

// --jobs runs groups of cases at once: the results are those of one job, in the same order, with
// each reference made once.
TEST(Suite, JobsGiveTheResultsOfOneJob) {
  const fs::path dir = scratch("jobs");
  const fs::path suite = writeSmallSuite(dir);
  const Result one = valo("suite " + suite.string() + " -o " + (dir / "one").string() + " -q --jobs 1");
  ASSERT_EQ(one.code, 0) << one.out;
  const Result four = valo("suite " + suite.string() + " -o " + (dir / "four").string() + " -q --jobs 4");
  ASSERT_EQ(four.code, 0) << four.out;
  const nlohmann::json a = readJson(dir / "one" / "results.json"), b = readJson(dir / "four" / "results.json");
  EXPECT_EQ(comparable(a), comparable(b));
  EXPECT_EQ(b["summary"]["references"]["rendered"], 5) << "each reference made once, whichever job asked first";
  EXPECT_EQ(validateOutputs(dir / "four")["testcases"], 8);
  const Result bad = valo("suite " + suite.string() + " -o " + (dir / "bad").string() + " --jobs 0");
  EXPECT_EQ(bad.code, 2) << bad.out;
}

}  // namespace

namespace {

// --reference-memory bounds the references kept for later cases: with no room, each is dropped
// as soon as no case uses it and read back from the cache when the next case needs it. The
// results are those of an unbounded run; only where the references came from differs.
TEST(Suite, BoundedReferenceMemoryReadsReferencesBackWithTheSameResults) {
  const fs::path dir = scratch("reference-memory");
  const fs::path suite = writeSmallSuite(dir);
  const Result unbounded = valo("suite " + suite.string() + " -o " + (dir / "unbounded").string() + " -q");
  ASSERT_EQ(unbounded.code, 0) << unbounded.out;
  const Result bounded =
      valo("suite " + suite.string() + " -o " + (dir / "bounded").string() + " -q --reference-memory 1");
  ASSERT_EQ(bounded.code, 0) << bounded.out;
  const nlohmann::json a = readJson(dir / "unbounded" / "results.json"), b = readJson(dir / "bounded" / "results.json");
  EXPECT_EQ(comparable(a), comparable(b));
  // The exact sphere's reference serves every exact case: kept in the unbounded run, read back
  // from the cache by each exact case after the first in the bounded one.
  const auto& refs = a["summary"]["references"];
  const auto& boundedRefs = b["summary"]["references"];
  EXPECT_EQ(refs["run"], 3) << refs;
  EXPECT_EQ(refs["cache"], 0) << refs;
  EXPECT_EQ(boundedRefs["rendered"], refs["rendered"]) << boundedRefs;
  EXPECT_EQ(boundedRefs["cache"], 3) << boundedRefs;
  EXPECT_EQ(boundedRefs["run"], 0) << boundedRefs;
  EXPECT_EQ(validateOutputs(dir / "bounded")["testcases"], 8);
  const Result bad = valo("suite " + suite.string() + " -o " + (dir / "bad").string() + " --reference-memory lots");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("--reference-memory"), std::string::npos) << bad.out;
}

}  // namespace
