// valo stress: the numbers behind the bounds, measured again apart from valo's own measurement.
// The test renders the catalogue's scenes itself (the renderers are what stress measures) and
// counts with its own code what stress.json reports:
//   - invariance: the largest relative difference between a moved or scaled case and the case it
//     must render as, from OpenImageIO's image arithmetic;
//   - each software frame against its technique's ray-cast: the pixels covered in both, those over
//     the budget and those covered in one only, counted here in one plain loop. stress sets apart
//     the over-budget pixels that sub-pixel snapping explains (at_edges): the rest are its
//     interior, and its max error is the largest of theirs, so where none are set apart the two
//     maxima are the same number.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/studies/stress_catalogue.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using valo::studies::StressCase;

// One frame as an OpenImageIO buffer over the image's own pixels.
OIIO::ImageBuf wrap(const valo::scene::Image& image) {
  const OIIO::ImageSpec spec(image.width(), image.height(), image.channelCount(), OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, const_cast<float*>(image.pixels().data()));
}

// The largest |a - b| / max(1, |b|) over every pixel and channel, coverage included: stress's
// invariance, here as OpenImageIO's image arithmetic.
double maxRelativeDifference(const valo::scene::Image& a, const valo::scene::Image& b) {
  namespace algo = OIIO::ImageBufAlgo;
  const OIIO::ImageBuf A = wrap(a), B = wrap(b);
  const OIIO::ImageBuf relative = algo::div(algo::absdiff(A, B), algo::max(algo::abs(B), 1.0f));
  EXPECT_FALSE(relative.has_error()) << relative.geterror();
  const algo::PixelStats stats = algo::computePixelStats(relative);
  return *std::max_element(stats.max.begin(), stats.max.end());
}

// A frame against the ray-cast's image, counted with the definitions of docs/stress.md: colour
// error |frame - ray| / max(1, |ray|), the largest over R, G, B, where both cover the pixel.
struct Counts {
  std::size_t bothCovered = 0, overBudget = 0, coveredInOne = 0;
  double maxError = 0;
};

Counts count(const valo::scene::Image& ray, const valo::scene::Image& frame, double budget) {
  Counts n;
  const int alpha = ray.channel("A");
  for (int y = 0; y < ray.height(); ++y)
    for (int x = 0; x < ray.width(); ++x) {
      const bool a = ray.at(x, y, alpha) > 0, b = frame.at(x, y, frame.channel("A")) > 0;
      if (a != b) ++n.coveredInOne;
      if (!(a && b)) continue;
      double e = 0;
      for (const char* c : {"R", "G", "B"}) {
        const double r = ray.at(x, y, ray.channel(c)), f = frame.at(x, y, frame.channel(c));
        e = std::max(e, std::abs(f - r) / std::max(1.0, std::abs(r)));
      }
      ++n.bothCovered;
      n.overBudget += e > budget;
      n.maxError = std::max(n.maxError, e);
    }
  return n;
}

nlohmann::json runStress(const std::string& only, const fs::path& out) {
  fs::remove_all(out);
  const valo::test::Result r = valo::test::valo("stress --backends soft --only " + only + " -o " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  std::ifstream in(out / "stress.json");
  return nlohmann::json::parse(in);
}

std::map<std::string, StressCase> catalogue(const fs::path& meshDir) {
  std::map<std::string, StressCase> byName;
  for (StressCase& c : valo::studies::stressCatalogue(meshDir, false)) byName.emplace(c.name, std::move(c));
  return byName;
}

valo::realtime::Shading shadingNamed(const std::string& name) {
  return *valo::scene::valueOf(valo::realtime::kShadingNames, name);
}

TEST(StressNumbers, InvarianceIsTheLargestDifferenceFromTheUnmovedFrames) {
  const fs::path out = valo::test::scratchPath("stress-numbers-invariance");
  const nlohmann::json report = runStress("far-from-origin", out);
  const std::map<std::string, StressCase> cases = catalogue(out / "check-meshes");
  std::size_t checked = 0;
  for (const nlohmann::json& c : report["cases"]) {
    if (!c.contains("invariant_to")) continue;
    const std::string name = c["name"];
    const StressCase &moved = cases.at(name), &base = cases.at(c["invariant_to"]);
    const valo::scene::Image a = valo::reference::renderReference(moved.scene, {}).image,
                             b = valo::reference::renderReference(base.scene, {}).image;
    const double exact = maxRelativeDifference(a, b);
    EXPECT_DOUBLE_EQ(c["invariance"]["exact"].get<double>(), exact) << name;
    for (const valo::realtime::Shading technique : moved.techniques) {
      valo::realtime::RasterOptions o;
      o.shading = technique;
      const std::string key = "soft." + std::string(valo::realtime::shadingName(technique));
      const double soft = maxRelativeDifference(valo::realtime::rasterize(moved.scene, o).image,
                                                valo::realtime::rasterize(base.scene, o).image);
      EXPECT_DOUBLE_EQ(c["invariance"][key].get<double>(), soft) << name << " " << key;
      EXPECT_LE(soft, c["bounds"]["invariance"].get<double>()) << name << " " << key;
    }
    EXPECT_LE(exact, c["bounds"]["invariance"].get<double>()) << name;
    ++checked;
  }
  EXPECT_GE(checked, 5u) << "translated and scaled cases";
}

TEST(StressNumbers, RealtimeErrorsAreThePixelsCoveredInBothCountedAgain) {
  const fs::path out = valo::test::scratchPath("stress-numbers-realtime");
  std::size_t checked = 0, equalMaxima = 0;
  for (const char* category : {"grazing", "shininess", "hdr"}) {
    const nlohmann::json report = runStress(category, out);
    const std::map<std::string, StressCase> cases = catalogue(out / "check-meshes");
    for (const nlohmann::json& c : report["cases"]) {
      const std::string name = c["name"];
      const StressCase& sc = cases.at(name);
      const double budget = c["bounds"]["realtime"];
      for (const nlohmann::json& r : c["realtime"]) {
        const std::string id = name + " " + r["technique"].get<std::string>();
        valo::reference::ReferenceOptions ro;
        ro.surface = valo::reference::Surface::Phong;
        if (r["technique"] == "flat") ro.surface = valo::reference::Surface::Flat;
        if (r["technique"] == "gouraud") ro.surface = valo::reference::Surface::Gouraud;
        ro.segments = sc.segments;
        valo::realtime::RasterOptions o;
        o.shading = shadingNamed(r["technique"]);
        o.segments = sc.segments;
        const Counts n = count(valo::reference::renderReference(sc.scene, ro).image,
                               valo::realtime::rasterize(sc.scene, o).image, budget);
        const std::size_t interior = r["interior"], atEdges = r["at_edges"], over = r["over_bound"];
        EXPECT_EQ(interior + atEdges, n.bothCovered) << id;
        EXPECT_EQ(over + atEdges, n.overBudget) << id;
        EXPECT_EQ(r["coverage_differs"].get<std::size_t>(), n.coveredInOne) << id;
        const double reported = r["max_error"];
        if (atEdges == 0) {
          EXPECT_DOUBLE_EQ(reported, n.maxError) << id;
          ++equalMaxima;
        } else {
          EXPECT_LE(reported, n.maxError) << id << ": the interior is a subset of the pixels covered in both";
        }
        // The bound stress states, judged on this test's numbers: every pixel over the budget is
        // one stress explains by snapping, or one of the case's allowed outliers.
        if (n.overBudget > atEdges) {
          EXPECT_LE(n.overBudget - atEdges, c["bounds"].value("outliers", 0u)) << id;
        }
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20u);
  EXPECT_GE(equalMaxima, 1u) << "no frame where the two maxima must be the same number";
}

}  // namespace
