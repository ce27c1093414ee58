// The suite report (docs/suite.md, "The report") checked against results.json, which another
// writer makes: every row and piece of the page holds what results.json says of its case, the
// images it links exist, a self-contained report is one file, and headless Chromium pages,
// groups and shows a suite of more cases than a page holds, with no errors.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using valo::test::readText;
using valo::test::Result;
using valo::test::valo;

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("report-" + name); }

// The thesis' sphere under flat and Phong shading at `tessellations`, judged against both
// references at `size`; the exact gate is strict enough that the coarse cases fail.
fs::path writeSuite(const fs::path& dir, const std::string& tessellations, const std::string& size) {
  const fs::path file = dir / "suite.json";
  std::ofstream(file) << R"({"name": "report", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "lighting": ["phong", "blinn-phong"],
                 "tessellations": )"
                      << tessellations << R"(, "sizes": [")" << size << R"("],
                 "gates": {"same": "interior.p999<1e-4", "exact": "interior.rmse<0.03,flip.mean<0.2"}},
    "scenes": [{"scene": ")"
                      << VALO_DATA_DIR << R"(/scenes/thesis-sphere.json"}]})";
  return file;
}

// The page's data: the JSON of <script id="valo-data">, where "<\/" stands for "</".
json pageData(const fs::path& index) {
  const std::string html = readText(index);
  const std::string open = R"(<script id="valo-data" type="application/json">)";
  const auto begin = html.find(open);
  EXPECT_NE(begin, std::string::npos) << index;
  std::string text = html.substr(begin + open.size(), html.find("</script>", begin) - begin - open.size());
  for (std::size_t at = 0; (at = text.find("<\\/", at)) != std::string::npos;) text.replace(at, 3, "</");
  return json::parse(text);
}

// A piece of report/data/: "valoPiece(NAME,PAYLOAD);".
json piece(const fs::path& report, const std::string& name) {
  const std::string text = readText(report / "data" / (name + ".js"));
  const std::string head = "valoPiece(" + json(name).dump() + ",";
  EXPECT_EQ(text.rfind(head, 0), 0u) << name << ": " << text.substr(0, 80);
  return json::parse(text.substr(head.size(), text.rfind(");") - head.size()));
}

// A value of the page (six significant digits) against results.json's.
void expectShown(const json& shown, const json& exact, const std::string& what) {
  if (exact.is_number()) {
    ASSERT_TRUE(shown.is_number()) << what << ": " << shown;
    const double e = exact.get<double>();
    EXPECT_NEAR(shown.get<double>(), e, 1e-5 * std::abs(e) + 1e-300) << what;
  } else {
    EXPECT_EQ(shown, exact) << what;
  }
}

TEST(Report, EveryRowAndPieceHoldsWhatResultsJsonSaysOfItsCase) {
  const fs::path dir = scratch("pieces");
  const fs::path out = dir / "out";
  const Result r = valo("suite " + writeSuite(dir, "[8, 32]", "96x72").string() + " -o " + out.string() + " -q");
  ASSERT_EQ(r.code, 1) << "the coarse cases fail the exact gate: " << r.out;
  std::ifstream in(out / "results.json");
  const json results = json::parse(in);
  const json& cases = results["cases"];
  ASSERT_EQ(cases.size(), 16u);
  const json page = pageData(out / "report" / "index.html");
  EXPECT_EQ(page["results"]["summary"], results["summary"]);
  EXPECT_FALSE(page["results"].contains("cases"));
  EXPECT_FALSE(page.contains("images")) << "images are linked, not inlined";

  std::map<std::string, int> column;
  for (std::size_t k = 0; k < page["columns"].size(); ++k) column[page["columns"][k]] = int(k);
  const json& rows = page["rows"];
  ASSERT_EQ(rows.size(), cases.size());
  int failedTerms = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const json& c = cases[i];
    const json& row = rows[i];
    for (const char* key : {"id", "status", "scene", "technique", "lighting", "backend", "interpolation",
                            "tessellation", "width", "height", "against"})
      EXPECT_EQ(row[column[key]], c[key]) << c["id"] << " " << key;
    expectShown(row[column["ms"]], c["realtime"]["ms"], c["id"].get<std::string>() + " ms");
    EXPECT_EQ(row[column["reference"]], c["reference"]["source"]);
    json failed = json::array();
    for (const json& g : c["gates"])
      if (!g["pass"].get<bool>()) failed.push_back(g["term"]);
    EXPECT_EQ(row[column["failed"]], failed) << c["id"];
    EXPECT_EQ(failed.empty(), c["status"] == "pass") << c["id"];
    failedTerms += int(failed.size());
    // The images the page links, relative to report/.
    for (const std::string& png : {c["reference"]["png"].get<std::string>(), c["realtime"]["png"].get<std::string>(),
                                   c["files"]["heatmap"].get<std::string>(), c["files"]["signed"].get<std::string>()})
      EXPECT_TRUE(fs::is_regular_file(out / "report" / ".." / png)) << png;
  }
  EXPECT_GT(failedTerms, 0);

  // Each mask's metrics: [pixels, ssim, flip mean, then each statistic of each channel].
  for (const json& mask : page["masks"]) {
    const json list = piece(out / "report", "metrics-" + mask.get<std::string>());
    ASSERT_EQ(list.size(), cases.size()) << mask;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const json& m = cases[i]["metrics"][mask.get<std::string>()];
      const std::string what = cases[i]["id"].get<std::string>() + " " + mask.get<std::string>();
      expectShown(list[i][0], m["pixels"], what + " pixels");
      expectShown(list[i][1], m["ssim"], what + " ssim");
      expectShown(list[i][2], m["flip"]["mean"], what + " flip");
      std::size_t k = 3;
      for (const json& channel : page["channels"])
        for (const json& stat : page["stats"])
          expectShown(list[i][k++], m[channel.get<std::string>()][stat.get<std::string>()],
                      what + " " + channel.get<std::string>() + "." + stat.get<std::string>());
    }
  }
  // The records, in blocks: all of results.json's but the metrics and the digests.
  const json block = piece(out / "report", "cases-0");
  ASSERT_EQ(block.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    json expected = cases[i];
    expected.erase("metrics");
    expected.erase("digests");
    EXPECT_EQ(block[i], expected) << cases[i]["id"];
  }
}

TEST(Report, SelfContainedIsOneFileAndReplacesTheLinkedOne) {
  const fs::path dir = scratch("self-contained");
  const fs::path out = dir / "out", suite = writeSuite(dir, "[8]", "64x48");
  ASSERT_NE(valo("suite " + suite.string() + " -o " + out.string() + " -q").code, 2);
  ASSERT_TRUE(fs::is_regular_file(out / "report" / "data" / "cases-0.js"));
  ASSERT_NE(valo("suite " + suite.string() + " -o " + out.string() + " -q --self-contained").code, 2);
  EXPECT_FALSE(fs::exists(out / "report" / "data")) << "the linked report's pieces are removed";
  const json page = pageData(out / "report" / "index.html");
  std::ifstream in(out / "results.json");
  const json results = json::parse(in);
  for (const json& c : results["cases"])
    for (const std::string& png : {c["reference"]["png"].get<std::string>(), c["files"]["heatmap"].get<std::string>()})
      EXPECT_EQ(page["images"].value(png, "").rfind("data:image/png;base64,", 0), 0u) << png;
  EXPECT_EQ(page["inline"]["cases-0"].size(), results["cases"].size());
  const Result dom = valo::test::chromiumDom(out / "report" / "index.html", dir / "profile", dir / "console.txt");
  ASSERT_EQ(dom.code, 0) << dom.out;
  const std::string html = dom.out.substr(0, dom.out.find("<head>"));
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  EXPECT_NE(html.find("data-shown=\"thesis-sphere."), std::string::npos) << html;
}

// 2 techniques x 2 lighting models x 30 tessellations x 2 references = 240 cases: three pages.
TEST(Report, ChromiumPagesAndGroupsASuiteOfMoreCasesThanAPageHolds) {
  const fs::path dir = scratch("pages");
  const fs::path out = dir / "out";
  std::string tessellations = "[";
  for (int t = 3; t < 33; ++t) tessellations += (t > 3 ? ", " : "") + std::to_string(t);
  const Result r =
      valo("suite " + writeSuite(dir, tessellations + "]", "32x24").string() + " -o " + out.string() + " -q --jobs 2");
  ASSERT_EQ(r.code, 1) << r.out;
  std::ifstream in(out / "results.json");
  const json results = json::parse(in);
  ASSERT_EQ(results["cases"].size(), 240u);
  std::map<std::string, int> failing;  // gate term -> cases failing it
  int failedCases = 0;
  for (const json& c : results["cases"]) {
    failedCases += c["status"] != "pass";
    for (const json& g : c["gates"])
      if (!g["pass"].get<bool>()) ++failing[g["term"]];
  }
  ASSERT_FALSE(failing.empty());

  const Result dom = valo::test::chromiumDom(out / "report" / "index.html", dir / "profile", dir / "console.txt");
  ASSERT_EQ(dom.code, 0) << dom.out;
  const std::string& page = dom.out;
  const std::string html = page.substr(0, page.find("<head>"));
  EXPECT_NE(html.find("data-errors=\"0\""), std::string::npos) << html;
  EXPECT_NE(html.find("data-summary-ms=\""), std::string::npos) << html;
  EXPECT_NE(html.find("data-ready-ms=\""), std::string::npos) << html;
  EXPECT_NE(page.find("240 of 240 cases; page 1 of 3"), std::string::npos) << "the pager";
  const std::string table = page.substr(page.find("id=\"table\""));
  std::size_t rows = 0;
  for (std::size_t at = 0; (at = table.find("<tr class=\"case", at)) != std::string::npos; ++at) ++rows;
  EXPECT_EQ(rows, 100u) << "one page of the table";
  // The summary counts the failed cases of each gate term as results.json does.
  for (const auto& [term, n] : failing) {
    std::string escaped;
    for (char ch : term) escaped += ch == '<' ? std::string("&lt;") : std::string(1, ch);
    const std::string cell = "<td class=\"id\">" + escaped + "</td><td>" + std::to_string(n) + "</td>";
    EXPECT_NE(page.find(cell), std::string::npos) << term << " failed in " << n << " cases";
  }
  const std::string technique = "<td class=\"id\">flat</td><td>120</td>";
  EXPECT_NE(page.find(technique), std::string::npos) << "the technique group of 120 cases";
  EXPECT_GT(failedCases, 0);
}

}  // namespace
