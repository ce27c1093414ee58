// valo stress: every adversarial configuration of docs/stress.md is in the report with its numbers,
// through the reference, the software rasterizer and (where built) GL, and every case keeps the
// bounds it states. The expected list is written here from docs/stress.md, not read from valo.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::test::readJson;

fs::path scratch(const std::string& name) { return valo::test::scratchPath("stress-" + name); }

// Every frame rendered, NaN-free and within its case's bounds (the exit code says the same; this
// checks the report's numbers against the report's bounds independently).
void expectCaseHolds(const nlohmann::json& c, const std::set<std::string>& backends) {
  const std::string name = c["name"];
  EXPECT_TRUE(c["passed"].get<bool>()) << name << ": " << c["failures"].dump();
  EXPECT_EQ(c["reference_non_finite"], 0) << name;
  EXPECT_EQ(c["float_evaluation"]["non_finite"], 0) << name;
  EXPECT_GT(c["float_evaluation"]["samples"].get<int>(), 100) << name;
  std::set<std::string> seen;
  for (const auto& r : c["realtime"]) {
    ASSERT_FALSE(r.contains("error")) << name << ": " << r.dump();
    seen.insert(r["backend"].get<std::string>());
    EXPECT_EQ(r["non_finite"], 0) << name;
    EXPECT_GT(r["interior"].get<int>(), 100) << name << ": too few pixels compared";
    const double bound = c["bounds"]["realtime"], error = r["max_error"];
    if (error > bound) {
      // A driver's frames (gl, vulkan) may have driver_outliers more (stress_catalogue.hpp).
      const int driverOutliers = r["backend"] != "soft" ? c["bounds"].value("driver_outliers", 0) : 0;
      EXPECT_LE(r["over_bound"].get<int>(), c["bounds"]["outliers"].get<int>() + driverOutliers) << name;
      EXPECT_LE(error, c["bounds"]["outlier_max"].get<double>()) << name;
    }
  }
  EXPECT_EQ(seen, backends) << name;
  if (c["category"] ==
      "visibility") {  // object ids, exact against its fine tessellation and each frame against its ray-cast
    EXPECT_EQ(c["visibility"]["exact_vs_tessellated"], 0) << name;
    for (const auto& r : c["realtime"])
      EXPECT_EQ(r["visibility_differs"], 0) << name << " " << r["technique"] << " " << r["backend"];
  }
  if (c.contains("invariant_to")) {
    for (const auto& [k, v] : c["invariance"].items())
      EXPECT_LE(v.get<double>(), c["bounds"]["invariance"].get<double>()) << name << " " << k;
  }
}

std::set<std::string> builtBackends() {
  std::set<std::string> built = {"soft"};
#ifdef VALO_HAS_GL
  built.insert("gl");
#endif
#ifdef VALO_HAS_VULKAN
  built.insert("vulkan");
#endif
  return built;
}

TEST(Stress, EveryCaseOfTheIssueIsReportedAndKeepsItsBounds) {
  const fs::path out = scratch("catalogue");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("stress --no-large -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json report = readJson(out / "stress.json");
  EXPECT_EQ(report["schema"], "valo.stress/1");
  EXPECT_TRUE(report["passed"].get<bool>());

  std::set<std::string> names;
  for (const auto& c : report["cases"]) {
    names.insert(c["name"].get<std::string>());
    expectCaseHolds(c, builtBackends());
  }
  for (const char* expected : {"grazing-light-1e-07",
                               "light-tangent",
                               "light-behind",
                               "view-to-horizon",  // N.L, N.V to 1e-7
                               "shininess-1",
                               "shininess-10",
                               "shininess-100",
                               "shininess-1000",
                               "shininess-10000",
                               "shininess-100000",  // pow underflow
                               "l-equals-minus-v",
                               "l-nearly-minus-v",  // |L + V| -> 0
                               "translated-10000",
                               "translated-1e+06",
                               "translated-1e+07",
                               "scaled-0.0001",
                               "scaled-10000",
                               "point-light-on-surface",
                               "point-light-1e-9-above",
                               "intensity-1e4",
                               "mesh-degenerate-and-sliver",
                               "mesh-zero-normals",
                               "mesh-non-unit-normals",
                               "mesh-duplicate-vertices",
                               "near-far-1e6",
                               "crossing-near-plane",
                               "mesh-before-and-through-sphere",
                               "sphere-opened-by-near-back",
                               "sphere-opened-by-near-front-two-sided",
                               "sphere-opened-by-near-none-two-sided",
                               "inside-closed-mesh-back",
                               "inside-closed-mesh-none",
                               "cut-by-far",
                               "inconsistent-winding-back",
                               "inconsistent-winding-none"})
    EXPECT_TRUE(names.count(expected)) << "missing case " << expected;

  // The grazing cases reach what they claim, measured on the reference's own samples.
  for (const auto& c : report["cases"]) {
    if (c["name"] == "grazing-light-1e-07") {
      EXPECT_NEAR(c["min_n_dot_l"].get<double>(), 1e-7, 1e-9);
    } else if (c["name"] == "view-to-horizon") {
      EXPECT_LT(c["min_n_dot_v"].get<double>(), 1e-6);
    } else if (c["name"] == "translated-1e+07") {
      // Camera-relative evaluation is what keeps the far cases exact: in world space the float
      // evaluation would be far off.
      EXPECT_GT(c["float_evaluation"]["world_space_max_error"].get<double>(), 1e-2);
    }
  }
  const std::set<std::string> categories = {"grazing",     "shininess", "half-vector", "far-from-origin", "directions",
                                            "point-light", "hdr",       "mesh",        "depth",           "visibility"};
  for (const std::string& category : categories) EXPECT_TRUE(report["worst"].contains(category)) << category;

  std::ifstream md(out / "stress.md");
  const std::string text((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const std::string& name : names)
    EXPECT_NE(text.find("| " + name + " |"), std::string::npos) << name << " not in stress.md";
}

#ifndef __SANITIZE_ADDRESS__  // ASan's shadow memory would be measured too
TEST(Stress, TenMillionTrianglesStayWithinTheirMemoryBound) {
  const fs::path out = scratch("large");
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("stress --only mesh-10m-triangles -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json c = readJson(out / "stress.json")["cases"][0];
  EXPECT_GT(c["triangles"].get<int>(), 9'900'000);
  EXPECT_GT(c["peak_mib"].get<double>(), 0);
  EXPECT_LE(c["peak_mib"].get<double>(), c["bounds"]["peak_mib"].get<double>());
  expectCaseHolds(c, builtBackends());
}
#endif

TEST(Stress, AnUnknownCaseIsBadInput) {
  const valo::test::Result r = valo::test::valo("stress --only no-such-case -o " + scratch("unknown").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--only: no stress case or category is called 'no-such-case'"), std::string::npos) << r.out;
}

}  // namespace
