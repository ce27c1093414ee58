// valo figures: every figure written, every claim of the thesis measured and holding, and the
// fitted Blinn-Phong exponent near the known n_blinn ≈ 4 n_phong (an expectation from theory,
// not from valo). The numbers behind the Gouraud-for-matte claim are measured again here, apart
// from valo's compare: the same frames from `valo reference` and `valo raster`, read with
// OpenImageIO, their interior RMSE summed in long double by this test.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <OpenImageIO/imagebuf.h>
#include <glm/glm.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;

// Interior RMSE (covered in both: A > 0), R, G and B pooled, of two EXR files.
// (OIIO::ImageBuf::getchannel returns float.)
double interiorRmse(const fs::path& reference, const fs::path& test) {
  OIIO::ImageBuf a(reference.string()), b(test.string());
  EXPECT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT) && b.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << reference;
  const int w = a.spec().width, h = a.spec().height, alpha = a.spec().alpha_channel;
  EXPECT_EQ(b.spec().width, w);
  EXPECT_GE(alpha, 3) << reference << ": no coverage channel";
  long double sum = 0;
  std::size_t n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!(a.getchannel(x, y, 0, alpha) > 0 && b.getchannel(x, y, 0, alpha) > 0)) continue;
      for (int c = 0; c < 3; ++c) {
        // Δ formed in float, as docs/compare.md defines it; squared and summed in long double.
        const long double d = b.getchannel(x, y, 0, c) - a.getchannel(x, y, 0, c);
        sum += d * d, ++n;
      }
    }
  EXPECT_GT(n, 1000u) << reference;
  return double(std::sqrt(sum / (long double)n));
}

// The claim "Gouraud shading suffices for matte surfaces": its four RMSEs against this test's,
// from the matte and the specular scene files, and its verdict against its criterion applied to
// them.
void expectGouraudClaimMeasuredAgain(const nlohmann::json& claim, const fs::path& dir, const std::string& matte,
                                     const std::string& specular) {
  std::map<std::string, double> rmse;
  for (const auto& [key, file] : {std::pair{"matte", matte}, std::pair{"specular", specular}}) {
    const fs::path ref = dir / (std::string(key) + ".exact.exr");
    ASSERT_EQ(valo::test::valo("reference " + file + " -o " + ref.string()).code, 0);
    for (const char* shading : {"gouraud", "phong"}) {
      const fs::path frame = dir / (std::string(key) + "." + shading + ".exr");
      ASSERT_EQ(valo::test::valo("raster " + file + " --shading " + shading + " -o " + frame.string()).code, 0);
      const double ours = interiorRmse(ref, frame), theirs = claim["numbers"][key][std::string(shading) + "_rmse"];
      EXPECT_NEAR(theirs, ours, 1e-9 * ours) << key << " " << shading;
      rmse[std::string(key) + "." + shading] = ours;
    }
  }
  const double matteRatio = rmse["matte.gouraud"] / rmse["matte.phong"];
  const double shiny = rmse["specular.gouraud"] / rmse["specular.phong"];
  EXPECT_EQ(claim["holds"].get<bool>(), matteRatio <= 2 && shiny > 2 && shiny > 2 * matteRatio)
      << "matte ratio " << matteRatio << ", specular ratio " << shiny;
}

// The hybrid's claim: its specular object's error is all-Phong's (the same pixels), its matte
// object's all-Gouraud's and within 2x of all-Phong's, and its verdict the one its interval
// allows (app/studies/timing_verdict.hpp); the timing itself is not asserted.
void expectHybridVerdictFollowsItsNumbers(const nlohmann::json& claim) {
  const auto& error = claim["numbers"]["error_against_exact"];
  const double specular = error["hybrid"]["object_rmse"]["specular"], matte = error["hybrid"]["object_rmse"]["matte"];
  EXPECT_EQ(specular, error["phong"]["object_rmse"]["specular"].get<double>());
  EXPECT_EQ(matte, error["gouraud"]["object_rmse"]["matte"].get<double>()) << "the matte sphere is drawn with Gouraud";
  EXPECT_LE(matte, 2 * error["phong"]["object_rmse"]["matte"].get<double>());
  const auto& interval = claim["numbers"]["hybrid_over_phong"];
  const double low = interval["ci95"][0], high = interval["ci95"][1], ratio = interval["median_ratio"];
  EXPECT_LE(low, ratio);
  EXPECT_GE(high, ratio);
  const std::string verdict = high < 1 ? "supports" : low > 1 ? "contradicts" : "not distinguishable";
  EXPECT_EQ(claim["verdict"], verdict) << claim.dump(1);
}

// "A costs less than B" from an interval of A / B; "within the budget" from an interval of the
// median frame time.
std::string verdictOf(const nlohmann::json& interval, double one) {
  const double low = interval["ci95"][0], high = interval["ci95"][1];
  return high < one ? "supports" : low > one ? "contradicts" : "not distinguishable";
}

// The cost claims' verdicts are those their reported intervals allow (the decision, not the
// timings, is what a test can check), and their rows cover what the claims say they measure.
void expectCostVerdictsFollowTheirIntervals(const nlohmann::json& blinn, const nlohmann::json& perVertex,
                                            const nlohmann::json& budget) {
  EXPECT_EQ(blinn["verdict"], verdictOf(blinn["numbers"]["blinn_over_phong"], 1)) << blinn.dump(1);
  const auto& rows = perVertex["numbers"]["rows"];
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& row : rows) EXPECT_EQ(row["verdict"], verdictOf(row["gouraud_over_phong"], 1)) << row;
  EXPECT_EQ(perVertex["verdict"], rows[0]["verdict"]) << "the thesis' scale decides";
  EXPECT_EQ(rows[0]["triangles"], 360) << "the thesis' sphere: 20 segments, 10 rings";
  EXPECT_LT(rows[0]["triangles"].get<int>(), rows[2]["triangles"].get<int>());
  EXPECT_LT(rows[0]["covered_pixels"].get<int>(), rows[3]["covered_pixels"].get<int>()) << "1080p covers more";
  bool all = true, any = false;
  for (const auto& row : budget["numbers"]["rows"]) {
    const std::string v = verdictOf(row["frame_ms"], 1000.0 / 30);
    EXPECT_EQ(row["verdict"], v) << row;
    all &= v == "supports", any |= v == "contradicts";
  }
  EXPECT_EQ(budget["numbers"]["rows"].size(), 6u);
  EXPECT_EQ(budget["verdict"], any ? "contradicts" : all ? "supports" : "not distinguishable");
}

// The cost of the thesis' unrenormalized Phong normal, measured again from `valo raster` of a
// scene file with the variant and `valo reference` of the exact sphere.
void expectDefinitionCostMeasuredAgain(const nlohmann::json& definitions, const fs::path& dir) {
  const auto row = std::find_if(definitions.begin(), definitions.end(),
                                [](const auto& d) { return d["variant"] == "phong_normal"; });
  ASSERT_NE(row, definitions.end());
  std::ifstream in(std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json");
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["variants"] = {{"phong_normal", "interpolated"}};
  const fs::path file = dir / "thesis-sphere-interpolated.json", ref = dir / "specular.exact.exr",
                 frame = dir / "interpolated.phong.exr";
  std::ofstream(file) << scene.dump();
  ASSERT_EQ(valo::test::valo("raster " + file.string() + " --shading phong -o " + frame.string()).code, 0);
  const double ours = interiorRmse(ref, frame);
  EXPECT_NEAR((*row)["thesis_interior_rmse"].get<double>(), ours, 1e-9 * ours);
  EXPECT_GT(ours, 2 * (*row)["valo_interior_rmse"].get<double>()) << "N_I darkens the triangles' insides";
}

// The lighting-vector diagram's vectors, probed on the thesis' unit sphere at the origin: N is the
// closed-form normal P / |P|, every vector is unit, R mirrors L about N and H bisects L and V.
void expectLightingVectorsAreTheSpheres(const nlohmann::json& v) {
  const auto vec = [&](const char* k) { return glm::dvec3(v[k][0], v[k][1], v[k][2]); };
  const glm::dvec3 P = vec("position"), N = vec("N"), L = vec("L"), V = vec("V"), R = vec("R"), H = vec("H");
  EXPECT_NEAR(glm::length(P), 1, 1e-9) << "on the unit sphere";
  EXPECT_LT(glm::length(N - P / glm::length(P)), 1e-9) << "the sphere's closed-form normal";
  for (const glm::dvec3& u : {N, L, V, R, H}) EXPECT_NEAR(glm::length(u), 1, 1e-12);
  EXPECT_NEAR(glm::dot(R, N), glm::dot(L, N), 1e-12);
  EXPECT_LT(glm::length(glm::cross(glm::cross(L, N), glm::cross(R, N))), 1e-9) << "R in the plane of L and N";
  EXPECT_NEAR(glm::dot(H, L), glm::dot(H, V), 1e-12) << "H bisects L and V";
  EXPECT_NEAR(glm::dot(N, V), 0.5, 0.15 + 1e-9) << "half turned from the eye";
}

TEST(Figures, RegeneratesTheFiguresAndEveryClaimHoldsWithItsNumbers) {
  const fs::path out = valo::test::scratchPath("figures");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("figures --data " + std::string(VALO_DATA_DIR) + " -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "figures.json");
  const auto j = nlohmann::json::parse(in);
  std::set<int> numbers;
  for (const auto& f : j["figures"]) {
    numbers.insert(f["figure"].get<int>());
    EXPECT_TRUE(fs::exists(out / f["image"].get<std::string>())) << f;
    EXPECT_TRUE(fs::exists(out / f["strip"].get<std::string>())) << f;
  }
  EXPECT_EQ(numbers, (std::set<int>{1, 3, 7, 9, 10, 12}));
  EXPECT_TRUE(fs::exists(out / "fig10-composite.png")) << "figure 10 as the thesis composes it";
  EXPECT_TRUE(fs::exists(out / "vectors.png"));
  expectLightingVectorsAreTheSpheres(j["vectors"]);
  ASSERT_EQ(j["claims"].size(), 10u);
  for (const auto& c : j["claims"]) {
    EXPECT_TRUE(c["holds"].get<bool>()) << c.dump(1);
    EXPECT_FALSE(c["numbers"].empty()) << c["claim"];
    EXPECT_EQ(c["command"], "valo figures -o OUT --backend soft --rounds 15") << c["claim"];
  }
  const auto claim = [&](const std::string& start) {
    for (const auto& c : j["claims"])
      if (c["claim"].get<std::string>().rfind(start, 0) == 0) return c;
    ADD_FAILURE() << "no claim \"" << start << "...\"";
    return nlohmann::json::object();
  };
  const nlohmann::json blinnFit = claim("Blinn-Phong needs");  // kept: the loop below reads into it
  for (const auto& fit : blinnFit["numbers"]["fits"]) {
    EXPECT_GT(fit["ratio"].get<double>(), 3.0) << fit;
    EXPECT_LT(fit["ratio"].get<double>(), 5.0) << fit;
  }
  EXPECT_TRUE(fs::exists(out / "figures.md"));
  ASSERT_EQ(j["claims"][2]["claim"], "Gouraud shading suffices for matte surfaces");
  expectGouraudClaimMeasuredAgain(j["claims"][2], out, std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere-matte.json",
                                  std::string(VALO_DATA_DIR) + "/scenes/thesis-sphere.json");
  // The thesis' sphere at 640x480 is some 185 px across its radius: 20 segments leave an outline
  // whose flats lie pixels inside the circle (the sagitta R (1 - cos(pi / 20)) = 2.3 px at the
  // equator), as the constructed polygons of tests/app/outline_deviation_test.cpp do.
  EXPECT_GE(claim("under Phong shading")["numbers"]["outline_hausdorff_px"].get<double>(), 2);
  expectHybridVerdictFollowsItsNumbers(claim("the hybrid"));
  expectCostVerdictsFollowTheirIntervals(claim("Blinn-Phong costs less"), claim("lighting per vertex"),
                                         claim("every technique draws"));
  EXPECT_EQ(j["definitions"].size(), 4u);
  expectDefinitionCostMeasuredAgain(j["definitions"], out);  // after the Gouraud claim wrote specular.exact.exr
}

// Every claim on errors holds with the images drawn by a driver backend too (to the bounds that
// hold it to the reference), and each cost claim is timed on it.
void expectEveryClaimHoldsOn(const std::string& backend) {
  const fs::path out = valo::test::scratchPath("figures-" + backend);
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("figures --data " + std::string(VALO_DATA_DIR) + " --backend " +
                                                backend + " --rounds 5 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "figures.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["claims"].size(), 10u);
  for (const auto& c : j["claims"]) {
    EXPECT_TRUE(c["holds"].get<bool>()) << backend << ": " << c.dump(1);
    if (c["numbers"].contains("backend")) {
      EXPECT_EQ(c["numbers"]["backend"], backend) << c["claim"];
    }
  }
}

#ifdef VALO_HAS_GL
TEST(Figures, EveryClaimHoldsDrawnByTheGlBackend) { expectEveryClaimHoldsOn("gl"); }
#endif
#ifdef VALO_HAS_VULKAN
TEST(Figures, EveryClaimHoldsDrawnByTheVulkanBackend) { expectEveryClaimHoldsOn("vulkan"); }
#endif

// --tessellation and --size reach every figure and claim: the images are that size, the thesis'
// scale's row has 64 segments' triangles, and at 64 segments the outline is no longer polygonal
// beyond a pixel, so that claim fails (exit 1) while its numbers say why.
TEST(Figures, TessellationAndSizeReachEveryClaim) {
  const fs::path out = valo::test::scratchPath("figures-64");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("figures --data " + std::string(VALO_DATA_DIR) +
                                                " --tessellation 64 --size 320x240 --rounds 3 -o " + out.string());
  EXPECT_EQ(r.code, 1) << r.out;
  std::ifstream in(out / "figures.json");
  const auto j = nlohmann::json::parse(in);
  for (const auto& c : j["claims"]) {
    const std::string name = c["claim"];
    if (name.rfind("under Phong shading", 0) == 0) {
      EXPECT_FALSE(c["holds"].get<bool>()) << c.dump(1);
      EXPECT_LT(c["numbers"]["outline_hausdorff_px"].get<double>(), 2);
    }
    if (name.rfind("lighting per vertex", 0) == 0) {
      EXPECT_EQ(c["numbers"]["rows"][0]["triangles"], 2 * 64 * 32 - 2 * 64) << "a 64 x 32 UV sphere";
    }
  }
  const OIIO::ImageBuf png((out / "fig12-phong.png").string());
  EXPECT_EQ(png.spec().width, 320);
  EXPECT_EQ(png.spec().height, 240);
}

// `--scene`: every claim on a scene of meshes (data/scenes/meshes.json at 320x180). The matte
// scene it derives is the scene with every k_s = 0 (written here as a scene file and measured again
// through `valo reference` and `valo raster`); its hybrid is the objects beside their matte twins;
// the outline claim does not apply to meshes; the exit code is whether every claim holds.
TEST(Figures, EveryClaimOnAnyScene) {
  const fs::path out = valo::test::scratchPath("figures-scene");
  fs::remove_all(out);
  fs::create_directories(out);
  std::ifstream in(std::string(VALO_DATA_DIR) + "/scenes/meshes.json");
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["camera"]["width"] = 320, scene["camera"]["height"] = 180;
  const fs::path specular = out / "meshes.json", matte = out / "meshes-matte.json";
  std::ofstream(specular) << scene.dump();
  for (auto& o : scene["objects"]) o["material"]["ks"] = {0, 0, 0};
  std::ofstream(matte) << scene.dump();
  const valo::test::Result r =
      valo::test::valo("figures --scene " + specular.string() + " --rounds 3 -o " + (out / "figures").string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  std::ifstream result(out / "figures" / "figures.json");
  const auto j = nlohmann::json::parse(result);
  EXPECT_EQ(j["scenes"]["scene"], specular.string());
  ASSERT_EQ(j["claims"].size(), 10u);
  bool all = true;
  for (const auto& c : j["claims"]) {
    all &= c["holds"].get<bool>();
    EXPECT_NE(c["command"].get<std::string>().find("--scene " + specular.string()), std::string::npos);
    if (c["claim"].get<std::string>().rfind("under Phong shading", 0) == 0) {
      EXPECT_EQ(c["verdict"], "not applicable") << c.dump(1);
    }
    if (c["claim"].get<std::string>().rfind("the hybrid", 0) == 0) {
      const auto& objects = c["numbers"]["error_against_exact"]["hybrid"]["object_rmse"];
      EXPECT_EQ(objects.size(), 6u) << "three meshes beside their matte twins: " << objects;
      // The Phong twin's pixels are all-Phong's, the matte twin's all-Gouraud's.
      EXPECT_EQ(objects["bunny-0"], c["numbers"]["error_against_exact"]["phong"]["object_rmse"]["bunny-0"]);
      EXPECT_EQ(objects["bunny-1"], c["numbers"]["error_against_exact"]["gouraud"]["object_rmse"]["bunny-1"]);
    }
  }
  EXPECT_EQ(r.code, all ? 0 : 1) << r.out;
  ASSERT_EQ(j["claims"][2]["claim"], "Gouraud shading suffices for matte surfaces");
  expectGouraudClaimMeasuredAgain(j["claims"][2], out, matte.string(), specular.string());
}

// --sweep: each claim's measure at every tessellation, against the UV sphere's closed-form
// triangle count 2 n (n / 2) − 2 n; each point the number its own run's figures.json holds at the
// claim's measure; flat's edge steps shrink as the mesh gets finer (each triangle's normal nearer
// its neighbours'); and the page plots every claim.
TEST(Figures, SweepPlotsEveryClaimAgainstTriangles) {
  const fs::path out = valo::test::scratchPath("figures-sweep");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("figures --data " + std::string(VALO_DATA_DIR) +
                                                " --sweep 16,8 --size 200x150 --rounds 3 -o " + out.string());
  ASSERT_TRUE(r.code == 0 || r.code == 1) << r.out;
  std::ifstream in(out / "sweep.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["claims"].size(), 10u);
  for (const auto& c : j["claims"]) {
    ASSERT_EQ(c["points"].size(), 2u) << c["claim"];
    for (const auto& p : c["points"]) {
      const int n = p["tessellation"];
      EXPECT_EQ(p["triangles"], 2 * n * (n / 2) - 2 * n) << "sorted: 8 first";
      std::ifstream run(out / p["folder"].get<std::string>() / "figures.json");
      const auto figures = nlohmann::json::parse(run);
      const auto own = std::find_if(figures["claims"].begin(), figures["claims"].end(),
                                    [&](const auto& f) { return f["claim"] == c["claim"]; });
      ASSERT_NE(own, figures["claims"].end());
      const nlohmann::json::json_pointer at(c["measure"].get<std::string>());
      EXPECT_EQ(p["value"], (*own)["numbers"].at(at)) << c["claim"] << " at " << n;
      EXPECT_NE(p["command"].get<std::string>().find("--tessellation " + std::to_string(n)), std::string::npos);
    }
  }
  const auto& flat = j["claims"][0];
  ASSERT_EQ(flat["measure"], "/flat_step_over_exact_step");
  EXPECT_GT(flat["points"][0]["value"].get<double>(), flat["points"][1]["value"].get<double>());
  std::ifstream csv(out / "sweep.csv");
  std::string line;
  int lines = 0;
  while (std::getline(csv, line)) ++lines;
  EXPECT_EQ(lines, 1 + 10 * 2) << "a header and a row per claim and tessellation";

  const valo::test::Result page = valo::test::chromiumDom(out / "sweep.html", out / "profile", out / "chromium.log");
  ASSERT_EQ(page.code, 0) << page.out;
  const std::string html = page.out.substr(0, page.out.find("<head>"));
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  const auto painted = nlohmann::json::parse(valo::test::htmlAttribute(html, "data-charts"));
  EXPECT_EQ(painted.size(), 10u) << html;
  for (const auto& [chart, pixels] : painted.items()) EXPECT_GT(pixels.get<int>(), 1000) << chart;
}

TEST(Figures, ASweepNeedsAnAnalyticShape) {
  const fs::path out = valo::test::scratchPath("figures-sweep-meshes");
  fs::remove_all(out);
  const std::string scene = std::string(VALO_DATA_DIR) + "/scenes/meshes.json";
  const valo::test::Result r = valo::test::valo("figures --scene " + scene + " --sweep 8,16 -o " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(scene + ": --sweep"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "sweep.json"));
  const valo::test::Result both = valo::test::valo("figures --sweep 8,16 --tessellation 8 -o " + out.string());
  EXPECT_EQ(both.code, 2) << both.out;
}

TEST(Figures, AnUnknownBackendIsABadInput) {
  const valo::test::Result r =
      valo::test::valo("figures --backend metal -o " + valo::test::scratchPath("figures-metal").string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--backend"), std::string::npos) << r.out;
}

}  // namespace
