// Mismatch tests (docs/gating.md, "Mismatch tests"): their values checked against
// OpenImageIO's RMSE of the two frames, a toggle that changes nothing failing, and shards
// leaving them to valo merge.
#include <filesystem>
#include <fstream>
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

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("mismatch-" + name); }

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

TEST(MismatchTest, PassesWhenTheToggleChangesTheImageAndFailsWhenNot) {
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

TEST(MismatchTest, ShardsLeaveTheirMismatchTestsToTheMerge) {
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

TEST(MismatchTest, WithoutAPairOrWithABadKeyIsRefused) {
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

}  // namespace
