// valo suite --retries (docs/gating.md, "Flakes") with a renderer that fails a set number of
// times: flaky after one bad attempt, no attempt after a pass, an error after every crash.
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

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("retries-" + name); }

// A renderer that counts its runs in `counter` and, for the first `bad` of them, exits 3
// (`mode` error) or draws flat shading where Phong was asked for (`mode` wrong); after that it
// has valo raster draw the case correctly.
fs::path writeUnreliableSuite(const fs::path& dir, int bad, const std::string& mode) {
  const fs::path script = dir / "unreliable.py";
  std::ofstream(script) << "import subprocess, sys\n"
                           "scene, out, size, technique, counter, bad, mode = sys.argv[1:8]\n"
                           "try:\n    n = int(open(counter).read())\n"
                           "except FileNotFoundError:\n    n = 0\n"
                           "open(counter, 'w').write(str(n + 1))\n"
                           "if n < int(bad):\n"
                           "    if mode == 'error':\n        sys.exit(3)\n"
                           "    technique = 'flat'\n"
                           "subprocess.run(['"
                        << VALO_EXECUTABLE
                        << "', 'raster', scene, '-o', out, '--size', size, '--shading', technique],\n"
                           "               check=True, stdout=subprocess.DEVNULL)\n";
  const nlohmann::json renderers = {{"unreliable",
                                     {{"command",
                                       {"python3", script.string(), "{scene}", "{output}", "{width}x{height}",
                                        "{technique}", (dir / "runs").string(), std::to_string(bad), mode}},
                                      {"techniques", {"phong"}}}}};
  const fs::path file = dir / "unreliable.json";
  std::ofstream(file) << R"({"name": "unreliable", "frames": 1, "renderers": )" << renderers.dump()
                      << R"(, "defaults": {"backends": ["unreliable"], "techniques": ["phong"], "sizes": ["64x48"],
                      "against": ["same"], "gates": {"same": "interior.p999<1e-4,interior.max<1e-3"}},
  "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json"}]})";
  return file;
}

std::vector<std::string> statuses(const nlohmann::json& c) {
  std::vector<std::string> out;
  for (const auto& a : c.value("attempts", nlohmann::json::array())) out.push_back(a["status"]);
  return out;
}

TEST(Retries, ACaseThatPassesOnARetryIsFlakyAndDoesNotFailTheRun) {
  for (const std::string mode : {"error", "wrong"}) {
    const fs::path dir = scratch("flaky-" + mode);
    const fs::path out = dir / "out";
    const Result r = valo("suite " + writeUnreliableSuite(dir, 1, mode).string() + " -o " + out.string() +
                          " --retries 2 --ci github");
    ASSERT_EQ(r.code, 0) << mode << "\n" << r.out;
    const nlohmann::json results = readJson(out / "results.json");
    const nlohmann::json& c = results["cases"][0];
    EXPECT_EQ(c["status"], "flaky") << mode;
    const std::string first = mode == "error" ? "error" : "fail";
    EXPECT_EQ(statuses(c), (std::vector<std::string>{first, "pass"})) << "no third attempt once it passed";
    EXPECT_EQ(valo::test::readText(dir / "runs"), "2");
    EXPECT_EQ(results["summary"]["flaky"], 1);
    EXPECT_EQ(results["summary"]["passed"], 1);
    EXPECT_EQ(results["summary"]["failed"], 0);
    ASSERT_EQ(c["warnings"].size(), 1u);
    EXPECT_EQ(c["warnings"][0].get<std::string>().rfind("flaky: " + first + ", pass in 2 attempts; attempt 1: ", 0), 0u)
        << c["warnings"];
    EXPECT_NE(r.out.find("1 passed (1 flaky)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("::warning file="), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("::error"), std::string::npos) << r.out;
    const std::string junit = valo::test::readText(out / "junit.xml");
    EXPECT_NE(junit.find(mode == "error" ? "<flakyError" : "<flakyFailure"), std::string::npos) << junit;
    EXPECT_EQ(junit.find("<failure"), std::string::npos) << junit;
    const Result valid = valo::test::validateResults(out);
    EXPECT_EQ(valid.code, 0) << valid.out;
  }
}

TEST(Retries, ACaseThatNeverPassesKeepsItsStatusAfterEveryRetry) {
  const fs::path dir = scratch("never");
  const fs::path out = dir / "out";
  const Result r =
      valo("suite " + writeUnreliableSuite(dir, 9, "error").string() + " -o " + out.string() + " --retries 2");
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json c = readJson(out / "results.json")["cases"][0];
  EXPECT_EQ(c["status"], "error") << "a renderer that crashes every time is never a pass";
  EXPECT_EQ(statuses(c), (std::vector<std::string>{"error", "error", "error"}));
  EXPECT_EQ(valo::test::readText(dir / "runs"), "3");
  // Without --retries the first failure is the result, and no attempts are recorded.
  const fs::path once = scratch("once");
  const Result single =
      valo("suite " + writeUnreliableSuite(once, 1, "wrong").string() + " -o " + (once / "out").string());
  EXPECT_EQ(single.code, 1) << single.out;
  const nlohmann::json s = readJson(once / "out" / "results.json")["cases"][0];
  EXPECT_EQ(s["status"], "fail");
  EXPECT_FALSE(s.contains("attempts"));
}

}  // namespace
