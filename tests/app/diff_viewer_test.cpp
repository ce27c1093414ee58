// The report's diff viewer (docs/gating.md, "The diff viewer") in headless Chromium: a script
// (diff_viewer_exercise.js) works each control and reads back the canvas, against what this
// test works out from the run's EXR and PNG files through OpenImageIO: the pixels in order of
// their error, their values, their sRGB at two exposures, the heatmap's colour. Also the files
// the viewer reads: the overlay of the pixels left out, the pixels pieces, the history of a case
// against a baseline store.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>
#include <vector>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using valo::test::Result;
using valo::test::valo;

constexpr int kWidth = 64, kHeight = 48;
constexpr int kIgnoredColumns = 21;  // the scene's ignore region: x < 21

fs::path writeSuite(const fs::path& dir, const std::string& sceneKeys) {
  const fs::path file = dir / "suite.json";
  std::ofstream(file) << R"({"name": "viewer", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "lighting": ["phong"], "tessellations": [8], "sizes": ["64x48"],
                 "gates": {"exact": "interior.rmse<0.05"}},
    "scenes": [{"scene": ")"
                      << VALO_DATA_DIR << R"(/scenes/thesis-sphere.json")" << sceneKeys << "}]}";
  return file;
}

const std::string kIgnoreLeftThird =
    R"(, "ignore": [{"rect": [0, 0, 21, 48], "size": "64x48", "note": "left third", "expires": "2999-12-31"}])";

// An image's R, G, B as OpenImageIO reads them (float; 8-bit files as their encoded values).
struct Rgb {
  int width = 0, height = 0;
  std::vector<float> values;
  std::array<float, 3> at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(width) + std::size_t(x));
    return {values[i], values[i + 1], values[i + 2]};
  }
};

Rgb readRgb(const fs::path& file) {
  OIIO::ImageBuf buf(file.string());
  EXPECT_TRUE(buf.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << file << ": " << buf.geterror();
  const OIIO::ImageSpec& spec = buf.spec();
  Rgb out{spec.width, spec.height, std::vector<float>(3 * std::size_t(spec.width) * std::size_t(spec.height))};
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x)
      for (int k = 0; k < 3; ++k) {
        const int channel = spec.channelindex(std::string(1, "RGB"[k]));
        out.values[3 * (std::size_t(y) * std::size_t(spec.width) + std::size_t(x)) + std::size_t(k)] =
            buf.getchannel(x, y, 0, channel < 0 ? k : channel);
      }
  return out;
}

// IEC 61966-2-1 and 8 bits, as a display shows linear light scaled by `scale`.
json displayed(const std::array<float, 3>& linear, double scale) {
  json out = json::array();
  for (float v : linear) {
    const double c = std::clamp(scale * double(v), 0.0, 1.0);
    out.push_back(std::lround(255 * (c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055)));
  }
  return out;
}

json bytes(const std::array<float, 3>& encoded) {
  json out = json::array();
  for (float v : encoded) out.push_back(std::lround(255 * double(v)));
  return out;
}

json readJsonFile(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

// The report's page with the exercise after its own scripts, and what it expects in expected.js.
// Returns the <html> element's attributes as Chromium left them.
std::string exercise(const fs::path& dir, const fs::path& out, const json& expected) {
  const fs::path report = out / "report";
  std::ofstream(report / "expected.js") << "const expected = " << expected.dump() << ";\n";
  fs::copy_file(fs::path(VALO_SOURCE_DIR) / "tests/app/diff_viewer_exercise.js", report / "exercise.js",
                fs::copy_options::overwrite_existing);
  std::string page = valo::test::readText(report / "index.html");
  page.insert(page.rfind("</body>"), "<script src=\"expected.js\"></script><script src=\"exercise.js\"></script>\n");
  std::ofstream(report / "viewer-test.html") << page;
  const Result dom = valo::test::chromiumDom(report / "viewer-test.html", dir / "profile", dir / "console.txt");
  EXPECT_EQ(dom.code, 0) << dom.out;
  return dom.out.substr(0, dom.out.find("<head>"));
}

TEST(DiffViewer, EachControlShowsWhatTheFilesHold) {
  const fs::path dir = valo::test::scratchFolder("diff-viewer");
  const fs::path out = dir / "out";
  const Result run =
      valo("suite " + writeSuite(dir, kIgnoreLeftThird).string() + " -o " + out.string() + " -q --self-contained");
  ASSERT_EQ(run.code, 1) << run.out;
  const Result valid = valo::test::validateResults(out);
  ASSERT_EQ(valid.code, 0) << valid.out;
  const json results = readJsonFile(out / "results.json");
  const json* failed = nullptr;
  const json* passed = nullptr;
  for (const json& c : results["cases"]) (c["status"] == "pass" ? passed : failed) = &c;
  ASSERT_TRUE(failed && passed) << "the suite needs a failing and a passing case";
  const json& c = *failed;

  // The overlay of the pixels left out: the ignore region purple, the rest black.
  ASSERT_TRUE(c["files"].contains("ignored")) << c["files"];
  const Rgb ignored = readRgb(out / c["files"]["ignored"].get<std::string>());
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      ASSERT_EQ(bytes(ignored.at(x, y)), x < kIgnoredColumns ? json({130, 80, 223}) : json({0, 0, 0})) << x << "," << y;

  // The pixels pieces: the cases that did not pass (ReportPixels::Failed).
  {
    const std::string html = valo::test::readText(out / "report" / "index.html");
    const std::string open = R"("pixels":[)";
    const auto at = html.find(open);
    ASSERT_NE(at, std::string::npos);
    const json listed = json::parse(html.substr(at + open.size() - 1, html.find(']', at) - at - open.size() + 2));
    json failing = json::array();
    for (const json& k : results["cases"])
      if (k["status"] != "pass") failing.push_back(k["index"]);
    EXPECT_EQ(listed, failing);
  }

  // The oracle: the pixels by their largest channel's |Δ|, the ignore region left out.
  const Rgb ref = readRgb(out / c["reference"]["exr"].get<std::string>());
  const Rgb test = readRgb(out / c["realtime"]["exr"].get<std::string>());
  ASSERT_EQ(ref.width, kWidth);
  std::vector<int> order;
  std::vector<double> error(std::size_t(kWidth) * kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = kIgnoredColumns; x < kWidth; ++x) {
      const int p = y * kWidth + x;
      for (int k = 0; k < 3; ++k)
        error[std::size_t(p)] = std::max(
            error[std::size_t(p)], std::abs(double(ref.at(x, y)[std::size_t(k)]) - test.at(x, y)[std::size_t(k)]));
      order.push_back(p);
    }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return error[std::size_t(a)] > error[std::size_t(b)]; });
  ASSERT_GT(error[std::size_t(order[1])], 0.0);
  const auto pixel = [](int p) { return json::array({p % kWidth, p / kWidth}); };
  const int px = order[0] % kWidth, py = order[0] / kWidth;  // pinned: the worst
  const int cx = order[1] % kWidth, cy = order[1] / kWidth;  // at the centre: the second worst
  const int ix = 20, iy = 24;                                // in the ignore region, on the sphere
  const Rgb heatmap = readRgb(out / c["files"]["heatmap"].get<std::string>());
  const json expected = {
      {"case", c["id"]},
      {"passedCase", (*passed)["id"]},
      {"width", kWidth},
      {"height", kHeight},
      {"worst", {pixel(order[0]), pixel(order[1])}},
      {"pinned", {{"reference", ref.at(px, py)}, {"test", test.at(px, py)}}},
      {"centre",
       {{"display", {{"reference", displayed(ref.at(cx, cy), 1)}, {"test", displayed(test.at(cx, cy), 1)}}},
        {"display2", {{"reference", displayed(ref.at(cx, cy), 4)}, {"test", displayed(test.at(cx, cy), 4)}}},
        {"heatmap", bytes(heatmap.at(cx, cy))}}},
      {"ignoredPixel", {ix, iy}},
      {"ignoredReference", displayed(ref.at(ix, iy), 1)}};
  ASSERT_GT(ref.at(ix, iy)[0], 0.f) << "the ignored pixel is meant to be on the sphere";

  const std::string html = exercise(dir, out, expected);
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  const std::string text = valo::test::htmlAttribute(html, "data-checks");
  ASSERT_FALSE(text.empty()) << "the exercise did not finish: " << html;
  const json checks = json::parse(text);
  EXPECT_GE(checks.size(), 30u) << checks.dump(1);
  for (const auto& [name, outcome] : checks.items()) EXPECT_EQ(outcome, "ok") << name;
}

TEST(DiffViewer, TheOverlayOfAmbiguousCoverageHoldsThePixelsLeftOut) {
  const fs::path dir = valo::test::scratchFolder("diff-viewer-ambiguity");
  const fs::path out = dir / "out";
  const Result run =
      valo("suite " + writeSuite(dir, R"(, "subpixel_bits": 4)").string() + " -o " + out.string() + " -q");
  ASSERT_NE(run.code, 2) << run.out;
  const json results = readJsonFile(out / "results.json");
  for (const json& c : results["cases"]) {
    const std::string coverage = c["coverage"];
    const auto at = coverage.find(" silhouette pixels within 2^-4 px");
    ASSERT_NE(at, std::string::npos) << coverage;
    const long leftOut = std::stol(coverage.substr(coverage.rfind("; ", at) + 2));
    if (leftOut == 0) {
      EXPECT_FALSE(c["files"].contains("ignored")) << c["id"];
      continue;
    }
    const Rgb overlay = readRgb(out / c["files"]["ignored"].get<std::string>());
    long orange = 0, other = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const json b = bytes(overlay.at(x, y));
        orange += b == json({255, 140, 0});
        other += b != json({255, 140, 0}) && b != json({0, 0, 0});
      }
    EXPECT_EQ(orange, leftOut) << c["id"] << ": " << coverage;
    EXPECT_EQ(other, 0) << c["id"];
  }
}

TEST(DiffViewer, ACaseShowsItsHistoryAgainstTheBaselineStore) {
  const fs::path dir = valo::test::scratchFolder("diff-viewer-history");
  const fs::path first = dir / "first", second = dir / "second", store = dir / "store";
  const std::string suite = writeSuite(dir, "").string();
  ASSERT_EQ(valo("suite " + suite + " -o " + first.string() + " -q").code, 1);
  const Result approve = valo("baseline approve " + first.string() + " --store " + store.string());
  ASSERT_EQ(approve.code, 0) << approve.out;
  const Result again = valo("suite " + suite + " -o " + second.string() + " -q --baseline " + store.string() +
                            " --regress interior.rmse:0");
  ASSERT_EQ(again.code, 1) << again.out;
  const Result valid = valo::test::validateResults(second);
  ASSERT_EQ(valid.code, 0) << valid.out;
  const json results = readJsonFile(second / "results.json");
  std::string shown;
  for (const json& c : results["cases"]) {
    ASSERT_EQ(c["baselines"].size(), 1u) << c["id"];
    const json& b = c["baselines"][0];
    EXPECT_TRUE(b["same_pixels"].get<bool>()) << c["id"] << ": the soft rasterizer draws the same frame again";
    EXPECT_TRUE(b["pass"].get<bool>()) << c["id"];
    EXPECT_EQ(b["regressions"][0]["value"], b["regressions"][0]["baseline"]) << c["id"];
    if (shown.empty() && c["status"] != "pass") shown = b["file"];
  }
  const Result dom = valo::test::chromiumDom(second / "report" / "index.html", dir / "profile", dir / "console.txt");
  ASSERT_EQ(dom.code, 0) << dom.out;
  const std::string html = dom.out.substr(0, dom.out.find("<head>"));
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  EXPECT_NE(html.find("&quot;values&quot;:true"), std::string::npos)
      << "the pixels piece, loaded as a script: " << html;
  const std::string history = dom.out.substr(dom.out.find("id=\"history\""));
  EXPECT_NE(history.find(shown), std::string::npos) << history.substr(0, 2000);
  EXPECT_NE(history.find("<td class=\"id\">this run</td>"), std::string::npos) << history.substr(0, 2000);
  EXPECT_NE(history.find("<td>yes</td>"), std::string::npos) << "same pixels";
}

}  // namespace
