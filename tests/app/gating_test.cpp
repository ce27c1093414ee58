// The gating features of docs/gating.md through valo suite, as a team uses them: warn: terms
// that report without failing, ranged terms whose unexpected pass fails, local and shift terms,
// ignore regions (rectangles and masks) that leave their pixels out until they expire,
// --retries with a renderer that fails a set number of times, expectations with conditions,
// mismatch tests (checked against OpenImageIO's RMSE of the two frames, and across shards) and
// the coverage-ambiguity mask. The pixel counts are checked
// against the images valo wrote, read back with OpenImageIO.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;
using valo::test::Result;
using valo::test::valo;

const std::string kData = VALO_DATA_DIR;

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("gating-" + name); }

// The thesis' sphere, Phong-shaded at 160x120, judged against the exact sphere: one case.
// `entry` adds keys to the scene entry.
fs::path writeSuite(const fs::path& dir, const std::string& gate, const std::string& entry = "") {
  const fs::path file = dir / "gating.json";
  std::ofstream(file) << R"({"name": "gating", "frames": 1,
    "defaults": {"techniques": ["phong"], "against": ["exact"], "sizes": ["160x120"], "tessellations": [16],
                 "gates": {"exact": ")"
                      << gate << R"("}},
    "scenes": [{"scene": ")"
                      << kData << "/scenes/thesis-sphere.json\"" << entry << "}]}";
  return file;
}

const char* kCase = "thesis-sphere.phong.phong.soft.t16.160x120.vs-exact";

TEST(Gating, AWarnTermReportsWithoutFailingTheCase) {
  const fs::path dir = scratch("warn");
  const fs::path out = dir / "out";
  const Result r = valo("suite " + writeSuite(dir, "interior.rmse<0.2,warn:interior.max<1e-9").string() + " -o " +
                        out.string() + " --ci github");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json results = readJson(out / "results.json");
  const nlohmann::json& c = results["cases"][0];
  EXPECT_EQ(c["status"], "pass");
  ASSERT_EQ(c["warnings"].size(), 1u) << c.dump(1);
  EXPECT_EQ(c["warnings"][0].get<std::string>().rfind("warn:interior.max<1e-9 (value ", 0), 0u) << c["warnings"];
  EXPECT_EQ(c["gates"][1]["outcome"], "fail");
  EXPECT_EQ(c["gates"][1]["warn"], true);
  EXPECT_EQ(c["gates"][1]["pass"], true);
  EXPECT_EQ(results["summary"]["warned"], 1);
  EXPECT_NE(r.out.find(std::string("warn ") + kCase + ": warn:interior.max<1e-9"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 with warnings"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(std::string("::warning file=") + (dir / "gating.json").string()), std::string::npos) << r.out;
  EXPECT_NE(valo::test::readText(out / "junit.xml").find("<system-out>warning: warn:interior.max&lt;1e-9"),
            std::string::npos);
  const Result valid = valo::test::validateResults(out);
  EXPECT_EQ(valid.code, 0) << valid.out;
}

TEST(Gating, AnUnexpectedPassFailsTheCaseAndSaysToTighten) {
  const fs::path dir = scratch("range");
  const fs::path out = dir / "out";
  // The Phong sphere's interior is far closer to the exact sphere than 0.5 in rmse.
  const Result r = valo("suite " + writeSuite(dir, "0.5<interior.rmse<0.9").string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("an unexpected pass: tighten the range"), std::string::npos) << r.out;
  const nlohmann::json c = readJson(out / "results.json")["cases"][0];
  EXPECT_EQ(c["status"], "fail");
  EXPECT_EQ(c["gates"][0]["outcome"], "unexpected-pass");
  EXPECT_LT(c["gates"][0]["value"].get<double>(), 0.5);
}

TEST(Gating, LocalAndShiftTermsAreComputedAndRecorded) {
  const fs::path dir = scratch("terms");
  const fs::path out = dir / "out";
  const Result r = valo("suite " + writeSuite(dir, "local(8)<1,silhouette.shift(1,0.05).fraction<=1").string() +
                        " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json c = readJson(out / "results.json")["cases"][0];
  const nlohmann::json& local = c["metrics"]["all"]["rgb"]["local"][0];
  EXPECT_EQ(local["size"], 8);
  EXPECT_EQ(c["gates"][0]["value"], local["mean"]);
  const nlohmann::json& shift = c["metrics"]["silhouette"]["shift"][0];
  EXPECT_EQ(shift["radius"], 1);
  EXPECT_EQ(c["gates"][1]["value"], shift["fraction"]);
  EXPECT_LE(shift["count"].get<std::size_t>(), c["metrics"]["silhouette"]["pixels"].get<std::size_t>());
  const Result valid = valo::test::validateResults(out);
  EXPECT_EQ(valid.code, 0) << valid.out;
}

// Pixels of the written images with x ≥ 80 that both cover (A > 0): the right half's interior.
std::size_t rightHalfInterior(const fs::path& out, const nlohmann::json& c) {
  OIIO::ImageBuf ref((out / c["reference"]["exr"].get<std::string>()).string());
  OIIO::ImageBuf test((out / c["realtime"]["exr"].get<std::string>()).string());
  std::size_t n = 0;
  for (int y = 0; y < 120; ++y)
    for (int x = 80; x < 160; ++x) n += ref.getchannel(x, y, 0, 3) > 0 && test.getchannel(x, y, 0, 3) > 0;
  return n;
}

TEST(Gating, AnIgnoreRegionLeavesItsPixelsOutUntilItExpires) {
  const fs::path dir = scratch("ignore");
  // The left half of the scene's 640x480 image as a rectangle, and as a 16x12 mask image.
  const Result made =
      valo::test::run("oiiotool --create 16x12 1 --fill:color=1 8x12+0+0 -o " + (dir / "left.png").string() + " 2>&1");
  ASSERT_EQ(made.code, 0) << made.out;
  const std::string gate = "interior.rmse<0.2";
  for (const std::string region : {R"("rect": [0, 0, 320, 480])", R"("mask": "left.png")"}) {
    const fs::path out = dir / "out";
    const Result r = valo(
        "suite " +
        writeSuite(dir, gate,
                   R"(, "ignore": [{)" + region + R"(, "note": "left half under review", "expires": "2999-12-31"}])")
            .string() +
        " -o " + out.string());
    ASSERT_EQ(r.code, 0) << region << "\n" << r.out;
    const nlohmann::json c = readJson(out / "results.json")["cases"][0];
    const nlohmann::json& m = c["metrics"];
    EXPECT_EQ(m["all"]["pixels"], 160 * 120 / 2) << region;
    EXPECT_EQ(m["interior"]["pixels"].get<std::size_t>() + m["silhouette"]["pixels"].get<std::size_t>() +
                  m["background"]["pixels"].get<std::size_t>(),
              9600u);
    EXPECT_EQ(m["interior"]["pixels"].get<std::size_t>(), rightHalfInterior(out, c)) << region;
    EXPECT_NE(c["coverage"].get<std::string>().find("9600 pixels ignored"), std::string::npos) << c["coverage"];
  }
  // Expired yesterday or long ago: compared again, and the case fails naming the ignore.
  const fs::path out = dir / "expired";
  const Result r =
      valo("suite " +
           writeSuite(
               dir, gate,
               R"(, "ignore": [{"rect": [0, 0, 320, 480], "note": "left half under review", "expires": "2020-01-01"}])")
               .string() +
           " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("ignore rect [0, 0, 320, 480] until 2020-01-01"), std::string::npos) << r.out;
  const nlohmann::json c = readJson(out / "results.json")["cases"][0];
  EXPECT_EQ(c["metrics"]["all"]["pixels"], 160 * 120);
  EXPECT_NE(c["gates"].back()["reason"].get<std::string>().find("expired (\"left half under review\")"),
            std::string::npos)
      << c["gates"];
}

TEST(Gating, AnIgnoreWithoutANoteOrAValidDateIsRefusedNamingIt) {
  const fs::path dir = scratch("ignore-bad");
  const std::pair<std::string, std::string> bad[] = {
      {R"({"rect": [0, 0, 10, 10], "expires": "2999-01-01"})", "scenes[0].ignore[0]"},
      {R"({"rect": [0, 0, 10, 10], "note": " ", "expires": "2999-01-01"})", "must say why"},
      {R"({"rect": [0, 0, 10, 10], "note": "n", "expires": "2027-02-30"})", "expected a date YYYY-MM-DD"},
      {R"({"rect": [600, 0, 100, 10], "note": "n", "expires": "2999-01-01"})", "reaches outside the 640x480"},
      {R"({"note": "n", "expires": "2999-01-01"})", "needs one of"},
      {R"({"mask": "missing.png", "note": "n", "expires": "2999-01-01"})", "cannot read the mask"},
  };
  for (const auto& [region, message] : bad) {
    const Result r = valo("suite " + writeSuite(dir, "rmse<1", R"(, "ignore": [)" + region + "]").string() + " -o " +
                          (dir / "out").string());
    EXPECT_EQ(r.code, 2) << region << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << region << "\n" << r.out;
  }
}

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

TEST(Gating, ACaseThatPassesOnARetryIsFlakyAndDoesNotFailTheRun) {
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

TEST(Gating, ACaseThatNeverPassesKeepsItsStatusAfterEveryRetry) {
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

// Gouraud and Phong frames of the sphere, and flat shading with perspective and screen-space
// interpolation (which flat colours do not depend on), each pair checked by a must_differ.
fs::path writeMismatchSuite(const fs::path& dir, const std::string& mustDiffer) {
  const fs::path file = dir / "differ.json";
  std::ofstream(file) << R"({"name": "differ", "frames": 1,
    "defaults": {"techniques": ["flat", "gouraud", "phong"], "interpolations": ["perspective", "screen"],
                 "against": ["exact"], "sizes": ["96x72"], "tessellations": [12], "gates": {"exact": "rmse<1"}},
    "scenes": [{"scene": ")"
                      << kData << R"(/scenes/thesis-sphere.json", "must_differ": )" << mustDiffer << "}]}";
  return file;
}

const char* kDiffer = R"([{"vary": "technique", "between": ["gouraud", "phong"], "gate": "rmse>1e-4"},
                          {"vary": "interpolation", "between": ["perspective", "screen"], "gate": "rmse>1e-6"}])";

TEST(Gating, AMismatchTestPassesWhenTheToggleChangesTheImageAndFailsWhenNot) {
  const fs::path dir = scratch("differ");
  const fs::path out = dir / "out";
  const Result r = valo("suite " + writeMismatchSuite(dir, kDiffer).string() + " -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  const nlohmann::json results = readJson(out / "results.json");
  EXPECT_EQ(results["summary"]["failed"], 0) << "every case passed: the mismatch tests fail the run";
  // technique: gouraud → phong for each interpolation; interpolation: perspective → screen for
  // each technique.
  ASSERT_EQ(results["mismatches"].size(), 5u) << results["mismatches"].dump(1);
  EXPECT_EQ(results["summary"]["mismatches"], 5);
  for (const auto& m : results["mismatches"]) {
    const std::string id = m["id"];
    // The RMSE over R, G and B of the two frames, by OpenImageIO.
    OIIO::ImageBuf a((out / "realtime" / (m["a"].get<std::string>() + ".exr")).string());
    OIIO::ImageBuf b((out / "realtime" / (m["b"].get<std::string>() + ".exr")).string());
    OIIO::ROI rgb = a.roi();
    rgb.chbegin = 0, rgb.chend = 3;
    const auto oiio = OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f, rgb);
    EXPECT_NEAR(m["gates"][0]["value"].get<double>(), oiio.rms_error, 1e-6 * (1 + oiio.rms_error)) << id;
    const bool flat = id.rfind("thesis-sphere.flat.", 0) == 0;
    EXPECT_EQ(m["status"], flat ? "fail" : "pass") << id << ": rmse " << oiio.rms_error;
  }
  EXPECT_NE(r.out.find("fail thesis-sphere.flat.phong.soft.t12.96x72.differs-in-interpolation-screen: "
                       "thesis-sphere.flat.phong.soft.t12.96x72 and thesis-sphere.flat.phong.soft.screen.t12.96x72 "
                       "must differ: rmse>1e-6"),
            std::string::npos)
      << r.out;
  const Result valid = valo::test::validateResults(out);
  ASSERT_EQ(valid.code, 0) << valid.out;
  const nlohmann::json checked = nlohmann::json::parse(valid.out);
  EXPECT_EQ(checked["testcases"], 6 + 5);
  EXPECT_EQ(checked["failures"], 1);
  EXPECT_EQ(checked["declared_tests"], 11);
}

TEST(Gating, ShardsLeaveTheirMismatchTestsToTheMerge) {
  const fs::path dir = scratch("differ-shards");
  const fs::path suite = writeMismatchSuite(dir, kDiffer);
  const Result whole = valo("suite " + suite.string() + " -o " + (dir / "whole").string());
  ASSERT_EQ(whole.code, 1) << whole.out;
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const fs::path out = dir / ("shard" + std::to_string(k));
    const Result r = valo("suite " + suite.string() + " -o " + out.string() + " --shard " + std::to_string(k) +
                          "/3 --cache " + (dir / "cache").string());
    EXPECT_LE(r.code, 1) << r.out;
    EXPECT_LT(readJson(out / "results.json").value("mismatches", nlohmann::json::array()).size(), 5u);
    shards.append(" ").append(out.string());
  }
  const Result merged = valo("merge" + shards + " -o " + (dir / "merged").string());
  EXPECT_EQ(merged.code, 1) << merged.out;
  const nlohmann::json a = readJson(dir / "whole" / "results.json")["mismatches"];
  const nlohmann::json b = readJson(dir / "merged" / "results.json")["mismatches"];
  EXPECT_EQ(a, b) << "the merge judges every mismatch test as the unsharded run did";
}

TEST(Gating, AMismatchTestWithoutAPairOrWithABadKeyIsRefused) {
  const fs::path dir = scratch("differ-bad");
  const std::pair<std::string, std::string> bad[] = {
      {R"([{"vary": "backend", "between": ["soft", "gl"], "gate": "rmse>0"}])", "no two frames of this scene differ"},
      {R"([{"vary": "size", "between": ["a", "b"], "gate": "rmse>0"}])", "scenes[0].must_differ[0].vary"},
      {R"([{"vary": "technique", "between": ["flat", "flat"], "gate": "rmse>0"}])", "two different values"},
      {R"([{"vary": "technique", "between": ["flat", "phong"], "gate": "rmse>"}])", "must_differ[0].gate"},
  };
  for (const auto& [spec, message] : bad) {
    const Result r = valo("suite " + writeMismatchSuite(dir, spec).string() + " -o " + (dir / "out").string());
    EXPECT_EQ(r.code, 2) << spec << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << spec << "\n" << r.out;
  }
}

TEST(Gating, ACoverageAmbiguityMaskExcusesOnlyWhatTheRasterizersPrecisionAllows) {
  // Flat shading of the sphere at 64 segments, judged against the ray-cast of the same mesh and
  // against the exact sphere. The soft rasterizer snaps vertices to 1/256 px, so an edge moves by
  // at most 2^-9·√2 px: each silhouette pixel of the same-mesh case lies within 2^-8 px of the
  // ray-cast edge, and few within 2^-16. The exact sphere's silhouette differs by the
  // tessellation, far more than either.
  const fs::path dir = scratch("ambiguity");
  const auto run = [&](const std::string& extra, const std::string& name) {
    const fs::path file = dir / (name + ".json");
    std::ofstream(file) << R"({"name": "ambiguity", "frames": 1,
      "defaults": {"techniques": ["flat"], "sizes": ["1280x960"], "tessellations": [64])"
                        << extra << R"(},
      "scenes": [{"scene": ")"
                        << kData << R"(/scenes/thesis-sphere.json"}]})";
    const Result r = valo("suite " + file.string() + " -o " + (dir / name).string());
    EXPECT_EQ(r.code, 0) << r.out;
    std::map<std::string, nlohmann::json> byAgainst;
    const nlohmann::json results = readJson(dir / name / "results.json");
    for (const auto& c : results["cases"]) byAgainst[c["against"]] = c;
    return byAgainst;
  };
  auto plain = run("", "plain");
  auto bits8 = run(R"(, "subpixel_bits": 8)", "bits8");
  auto bits16 = run(R"(, "subpixel_bits": 16)", "bits16");
  const auto silhouette = [](const nlohmann::json& c) {
    return c.at("metrics").at("silhouette").at("pixels").get<std::size_t>();
  };
  ASSERT_GT(silhouette(plain["same"]), 0u) << "the same-mesh case needs a silhouette to excuse";
  EXPECT_EQ(silhouette(bits8["same"]), 0u) << bits8["same"]["coverage"];
  EXPECT_NE(bits8["same"]["coverage"].get<std::string>().find(std::to_string(silhouette(plain["same"])) +
                                                              " silhouette pixels within 2^-8 px"),
            std::string::npos)
      << bits8["same"]["coverage"];
  EXPECT_GT(silhouette(bits16["same"]), 0u) << "2^-16 px is finer than the rasterizer's snapping";
  EXPECT_GT(silhouette(bits8["exact"]), silhouette(plain["exact"]) * 9 / 10)
      << "the tessellation's silhouette stays judged";
  EXPECT_EQ(bits8["same"]["metrics"]["interior"]["pixels"], plain["same"]["metrics"]["interior"]["pixels"]);
}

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

TEST(Gating, AnExpectedFailureIsKnownAndItsUnexpectedPassFails) {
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

TEST(Gating, ABadExpectationIsRefusedNamingIt) {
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
