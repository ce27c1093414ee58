// The gate terms and regions of docs/gating.md through valo suite, as a team uses them: warn:
// terms that report without failing, ranged terms whose unexpected pass fails, local and shift
// terms, ignore regions (rectangles and masks) that leave their pixels out until they expire,
// the coverage-ambiguity mask, and bias(α) over a stochastic renderer's frames through valo
// compare and through a suite's renderer of several samples. The pixel counts are checked against the images valo
// wrote, read back with OpenImageIO.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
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

// A 32 × 32 RGB float EXR of `mean` plus Gaussian noise of σ `sigma` from `rng`.
void writeNoisy(const fs::path& file, float mean, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, sigma);
  std::vector<float> pixels(32 * 32 * 3);
  for (float& v : pixels) v = mean + (sigma > 0 ? noise(rng) : 0.0f);
  const auto out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(file.string(), OIIO::ImageSpec(32, 32, 3, OIIO::TypeDesc::FLOAT)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  out->close();
}

TEST(Gating, ABiasTermJudgesAStochasticRenderersFramesByTheirOwnNoise) {
  // 16 frames of Gaussian noise (σ 0.05) around 0.5, from one generator so that they are
  // independent: against 0.5 they are unbiased; against 0.6 each channel's t is about
  // 0.1 / (0.05 / 4) = 8, and nearly every pixel rejects.
  const fs::path dir = scratch("bias");
  std::mt19937 rng(7);
  std::string frames;
  for (int k = 0; k < 16; ++k) {
    writeNoisy(dir / ("frame" + std::to_string(k) + ".exr"), 0.5f, 0.05f, rng);
    if (k) frames += " --frame " + (dir / ("frame" + std::to_string(k) + ".exr")).string();
  }
  for (const float value : {0.5f, 0.6f}) {
    const fs::path ref = dir / (value == 0.5f ? "ref-unbiased.exr" : "ref-biased.exr");
    writeNoisy(ref, value, 0, rng);
    const Result r = valo("compare " + ref.string() + " " + (dir / "frame0.exr").string() + frames +
                          " --gate 'bias(0.01).count<=0' --json " + (dir / "m.json").string());
    const bool unbiased = value == 0.5f;
    EXPECT_EQ(r.code, unbiased ? 0 : 1) << value << "\n" << r.out;
    const nlohmann::json bias = readJson(dir / "m.json")["metrics"]["all"]["bias"][0];
    EXPECT_EQ(bias["frames"], 16);
    EXPECT_EQ(bias["tests"], 3 * 32 * 32);
    if (!unbiased) {
      EXPECT_GT(bias["count"].get<int>(), 32 * 32 * 9 / 10) << bias.dump();
    }
  }
  // Without the other frames there is nothing to measure the noise by.
  const Result alone = valo("compare " + (dir / "ref-unbiased.exr").string() + " " + (dir / "frame0.exr").string() +
                            " --gate 'bias(0.01).count<=0'");
  EXPECT_EQ(alone.code, 2) << alone.out;
  EXPECT_NE(alone.out.find("--frame FILE"), std::string::npos) << alone.out;
}

// A suite renderer of 8 samples: examples/minimal-renderer with zero-mean noise (σ 0.01) seeded
// by {sample}, judged against the ray-cast of the same tessellated surface, which it matches to
// 1e-4 without the noise: unbiased by construction. The same renderer with its normal left
// unnormalized is off by up to about 0.05 inside the sphere, t ≈ 0.05 / (0.01 / √8) ≈ 14, and
// fails. An ignore region of known size leaves its pixels untested.
fs::path writeStochasticSuite(const fs::path& dir, int samples, const std::string& gate, const std::string& entry) {
  const fs::path file = dir / "stochastic.json";
  const std::string command = std::string(R"(")") + VALO_MINIMAL_RENDERER +
                              R"(", "{gltf}", "{camera}", "{output}", "{lighting}", "--noise=0.01", "--seed={sample}")";
  std::ofstream(file) << R"({"name": "stochastic", "frames": 1,
    "renderers": {"noisy": {"command": [)"
                      << command << R"(], "samples": )" << samples << R"(, "techniques": ["phong"]},
                  "noisy-bug": {"command": [)"
                      << command << R"(, "--bug=unnormalized-normal"], "samples": )" << samples
                      << R"(, "techniques": ["phong"]}},
    "defaults": {"backends": ["noisy", "noisy-bug"], "techniques": ["phong"], "sizes": ["64x48"],
                 "against": ["same"], "tessellations": [16], "gates": {"same": ")"
                      << gate << R"("}},
    "scenes": [{"scene": ")"
                      << kData << "/scenes/thesis-sphere.json\"" << entry << "}]}";
  return file;
}

TEST(Gating, ABiasTermGatesASuiteRenderersSamples) {
  const fs::path dir = scratch("bias-suite");
  const fs::path out = dir / "out";
  const std::string ignore =
      R"(, "ignore": [{"rect": [0, 0, 10, 48], "size": "64x48", "note": "left edge", "expires": "2999-12-31"}])";
  const Result r =
      valo("suite " + writeStochasticSuite(dir, 8, "bias(0.01)<=0", ignore).string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.code, 1) << r.out;
  const nlohmann::json results = readJson(out / "results.json");
  ASSERT_EQ(results["cases"].size(), 2u);
  for (const nlohmann::json& c : results["cases"]) {
    const bool bugged = c["backend"] == "noisy-bug";
    EXPECT_EQ(c["status"], bugged ? "fail" : "pass") << c.dump(1);
    EXPECT_EQ(c["external"]["samples"], 8);
    EXPECT_EQ(c["realtime"]["frames"], 8);
    const nlohmann::json& argv = c["external"]["argv"];
    EXPECT_NE(std::find(argv.begin(), argv.end(), "--seed=7"), argv.end()) << argv << ": the last run's";
    const nlohmann::json& bias = c["metrics"]["all"]["bias"][0];
    EXPECT_EQ(bias["frames"], 8);
    EXPECT_EQ(bias["tests"], 3 * (64 - 10) * 48) << "the ignore region is not tested";
    if (bugged) {
      EXPECT_GT(bias["count"].get<int>(), 0);
      EXPECT_GE(bias["min_pixel"][0].get<int>(), 10) << "a rejection in the ignore region";
    }
  }
  const Result valid = valo::test::validateResults(out);
  EXPECT_EQ(valid.code, 0) << valid.out;
}

TEST(Gating, ABiasTermNeedsARendererOfSeveralSamples) {
  const fs::path dir = scratch("bias-one");
  // The soft backend draws one frame; so does a renderer of one sample.
  const Result soft = valo("suite " + writeSuite(dir, "bias(0.01)<=0").string() + " -o " + (dir / "a").string());
  EXPECT_EQ(soft.code, 2) << soft.out;
  EXPECT_NE(soft.out.find("backend 'soft' draws one frame"), std::string::npos) << soft.out;
  const Result one =
      valo("suite " + writeStochasticSuite(dir, 1, "bias(0.01)<=0", "").string() + " -o " + (dir / "b").string());
  EXPECT_EQ(one.code, 2) << one.out;
  EXPECT_NE(one.out.find("\"samples\" of 2 or more"), std::string::npos) << one.out;
}

// Each sample is a run of its own: the third of four failing makes the case an error naming it.
TEST(Gating, ASampleThatFailsMakesTheCaseAnError) {
  const fs::path dir = scratch("bias-failing-sample");
  const fs::path file = dir / "failing.json";
  std::ofstream(file) << R"({"name": "failing", "frames": 1,
    "renderers": {"flaky": {"command": ["/bin/sh", "-c", "[ {sample} -lt 2 ] && exec )"
                      << VALO_MINIMAL_RENDERER
                      << R"( {gltf} {camera} {output} --noise=0.01 --seed={sample}"], "samples": 4}},
    "defaults": {"backends": ["flaky"], "techniques": ["phong"], "sizes": ["64x48"], "against": ["same"],
                 "tessellations": [16], "gates": {"same": "bias(0.01)<=0"}},
    "scenes": [{"scene": ")"
                      << kData << "/scenes/thesis-sphere.json\"}]}";
  const Result r = valo("suite " + file.string() + " -o " + (dir / "out").string() + " -q");
  ASSERT_EQ(r.code, 1) << r.out;
  const nlohmann::json c = readJson(dir / "out" / "results.json")["cases"][0];
  EXPECT_EQ(c["status"], "error");
  EXPECT_NE(c["error"].get<std::string>().find("renderer 'flaky' (sample 2 of 4) exited with status 1"),
            std::string::npos)
      << c["error"];
}

}  // namespace
