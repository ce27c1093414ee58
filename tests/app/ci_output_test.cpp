// What valo shows in the CI system (app/suite/ci_output.hpp), checked against results.json and
// against the suite file's text: GitHub's annotations decoded by GitHub's documented escaping,
// pointing at the line of each case's scene entry (found here by reading the suite file), the
// step summary bounded and agreeing with the counts, GitLab's Code Quality report holding one
// issue per failed term; --ci auto with both systems' variables is bad input.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/run_valo.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using valo::test::readText;
using valo::test::Result;
using valo::test::valo;

fs::path scratch(const std::string& name) { return valo::test::scratchFolder("ci-" + name); }

json readJson(const fs::path& file) { return json::parse(readText(file)); }

// Two scenes, each entry on a line of its own; `gate` judges every exact case. The file's name
// holds ',', ':' and '%', which GitHub's properties must escape.
fs::path writeSuite(const fs::path& dir, const std::string& gate, const std::string& tessellations = "[8, 32]") {
  const fs::path file = dir / "gate,a:b%.json";
  std::ofstream(file) << "{\"name\": \"ci\", \"frames\": 1,\n"
                      << " \"defaults\": {\"techniques\": [\"flat\", \"phong\"], \"tessellations\": " << tessellations
                      << ", \"sizes\": [\"32x24\"],\n"
                      << "   \"gates\": {\"same\": \"interior.p999<1\", \"exact\": \"" << gate << "\"}},\n"
                      << " \"scenes\": [\n"
                      << "  {\"scene\": \"" << VALO_DATA_DIR << "/scenes/thesis-sphere.json\"},\n"
                      << "  {\"scene\": \"" << VALO_DATA_DIR << "/scenes/thesis-sphere-matte.json\"}]}\n";
  return file;
}

// The 1-based line of each scene entry, from the suite file's text: scene name -> line.
std::map<std::string, int> sceneLines(const fs::path& suite) {
  std::map<std::string, int> lines;
  std::istringstream in(readText(suite));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    for (const char* name : {"thesis-sphere-matte", "thesis-sphere"})
      if (line.find(std::string("/") + name + ".json") != std::string::npos) {
        lines[name] = n;
        break;
      }
  return lines;
}

// GitHub's unescaping of a workflow command's data and properties (%25 %0D %0A %3A %2C).
std::string unescape(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const std::string code = text.substr(i, 3);
    if (code == "%25")
      out += '%', i += 2;
    else if (code == "%0D")
      out += '\r', i += 2;
    else if (code == "%0A")
      out += '\n', i += 2;
    else if (code == "%3A")
      out += ':', i += 2;
    else if (code == "%2C")
      out += ',', i += 2;
    else
      out += text[i];
  }
  return out;
}

struct Annotation {
  std::string level;
  std::map<std::string, std::string> properties;  // unescaped
  std::string message;                            // unescaped
};

// "::LEVEL k=v,k=v::MESSAGE" lines of `out`. A property's value holds no raw ',' or ':' (they
// are escaped), so splitting on them is GitHub's own parsing.
std::vector<Annotation> annotations(const std::string& out) {
  std::vector<Annotation> list;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("::", 0) != 0) continue;
    Annotation a;
    const std::size_t space = line.find(' '), end = line.find("::", 2);
    a.level = line.substr(2, std::min(space, end) - 2);
    std::stringstream props(line.substr(space + 1, end - space - 1));
    for (std::string kv; std::getline(props, kv, ',');)
      a.properties[kv.substr(0, kv.find('='))] = unescape(kv.substr(kv.find('=') + 1));
    a.message = unescape(line.substr(end + 2));
    list.push_back(a);
  }
  return list;
}

TEST(CiOutput, GitHubAnnotationsPointAtEachFailingCasesSceneEntry) {
  const fs::path dir = scratch("github");
  const fs::path suite = writeSuite(dir, "interior.rmse<0.03,flip.mean<0.2"), out = dir / "out";
  const Result r = valo("suite " + suite.string() + " -o " + out.string() + " -q",
                        "GITHUB_ACTIONS=true GITHUB_STEP_SUMMARY=" + (dir / "summary.md").string());
  ASSERT_EQ(r.code, 1) << r.out;
  const json results = readJson(out / "results.json");
  const std::map<std::string, int> lines = sceneLines(suite);
  ASSERT_EQ(lines.size(), 2u);
  std::map<std::string, const json*> failing;
  for (const json& c : results["cases"])
    if (c["status"] != "pass") failing[c["id"]] = &c;
  ASSERT_GT(failing.size(), 1u);
  ASSERT_LT(failing.size(), 10u) << "each has an annotation of its own";

  const std::vector<Annotation> found = annotations(r.out);
  ASSERT_EQ(found.size(), failing.size()) << r.out;
  for (const Annotation& a : found) {
    EXPECT_EQ(a.level, "error");
    EXPECT_EQ(a.properties.at("file"), suite.string()) << "',', ':' and '%' escaped and unescaped";
    const std::string title = a.properties.at("title");
    ASSERT_EQ(title.rfind("valo fail ", 0), 0u) << title;
    const std::string id = title.substr(10);
    ASSERT_TRUE(failing.count(id)) << id;
    const json& c = *failing[id];
    EXPECT_EQ(a.properties.at("line"), std::to_string(lines.at(c["scene"]))) << id;
    std::string expected;
    for (const json& f : c["failures"]) {
      if (!expected.empty()) expected += '\n';
      expected += f.get<std::string>();
    }
    EXPECT_EQ(a.message, expected) << "one line per failure, newlines escaped";
  }

  const std::string summary = readText(dir / "summary.md");
  const json& s = results["summary"];
  EXPECT_NE(summary.find(fmt::format("{} cases: {} passed, {} failed, {} could not run", s["cases"].get<int>(),
                                     s["passed"].get<int>(), s["failed"].get<int>(), s["errors"].get<int>())),
            std::string::npos)
      << summary;
  for (const auto& [id, c] : failing) EXPECT_NE(summary.find("| `" + id + "` |"), std::string::npos) << id;
}

TEST(CiOutput, ManyFailuresGiveTenAnnotationsAndABoundedSummary) {
  const fs::path dir = scratch("many");
  // 2 scenes x 2 techniques x 8 tessellations x 2 references; every exact case fails.
  const fs::path suite = writeSuite(dir, "interior.rmse<1e-9", "[3, 4, 5, 6, 7, 8, 9, 10]"), out = dir / "out";
  const fs::path summaryFile = dir / "summary.md";
  std::ofstream(summaryFile) << "an earlier step's summary\n";
  const Result r = valo("suite " + suite.string() + " -o " + out.string() + " -q --ci github",
                        "GITHUB_STEP_SUMMARY=" + summaryFile.string());
  ASSERT_EQ(r.code, 1) << r.out;
  const json results = readJson(out / "results.json");
  const int failed = results["summary"]["failed"];
  ASSERT_EQ(failed, 32);
  const std::vector<Annotation> found = annotations(r.out);
  ASSERT_EQ(found.size(), 10u) << "GitHub shows ten errors a step";
  EXPECT_EQ(found.back().message.rfind(std::to_string(failed - 9) + " more cases failed", 0), 0u)
      << found.back().message;
  const std::string summary = readText(summaryFile);
  EXPECT_EQ(summary.rfind("an earlier step's summary\n", 0), 0u) << "appended, not replaced";
  std::size_t listed = 0;
  for (const json& c : results["cases"])
    listed += summary.find("| `" + c["id"].get<std::string>() + "` |") != std::string::npos;
  EXPECT_EQ(listed, 32u) << "32 fit under the 50 listed";
  EXPECT_NE(summary.find("| `interior.rmse<1e-9` | 32 |"), std::string::npos) << summary;

  // --ci none prints nothing, whatever the environment; a merge names the file without a line.
  const Result none = valo("suite " + suite.string() + " -o " + out.string() + " -q --ci none", "GITHUB_ACTIONS=true");
  EXPECT_TRUE(annotations(none.out).empty()) << none.out;
  const Result merged = valo("merge " + out.string() + " -o " + (dir / "merged").string() + " --ci github");
  ASSERT_EQ(merged.code, 1) << merged.out;
  const std::vector<Annotation> fromMerge = annotations(merged.out);
  ASSERT_EQ(fromMerge.size(), 10u) << merged.out;
  EXPECT_FALSE(fromMerge.front().properties.count("line"));
}

TEST(CiOutput, GitLabCodeQualityHoldsOneIssuePerFailedTerm) {
  const fs::path dir = scratch("gitlab");
  const fs::path suite = writeSuite(dir, "interior.rmse<0.03,flip.mean<0.2"), out = dir / "out";
  const Result r = valo("suite " + suite.string() + " -o " + out.string() + " -q", "GITLAB_CI=true");
  ASSERT_EQ(r.code, 1) << r.out;
  const json results = readJson(out / "results.json");
  const json report = readJson(out / "gl-code-quality-report.json");
  const std::map<std::string, int> lines = sceneLines(suite);
  std::size_t terms = 0;
  std::set<std::string> fingerprints;
  for (const json& c : results["cases"])
    for (const json& g : c["gates"])
      if (!g["pass"].get<bool>()) {
        ++terms;
        const auto issue = std::find_if(report.begin(), report.end(), [&](const json& i) {
          return i["description"].get<std::string>().rfind(
                     "valo " + c["id"].get<std::string>() + ": " + g["term"].get<std::string>(), 0) == 0;
        });
        ASSERT_NE(issue, report.end()) << c["id"] << " " << g["term"];
        EXPECT_EQ((*issue)["check_name"], "valo.gate");
        EXPECT_EQ((*issue)["severity"], "major");
        EXPECT_EQ((*issue)["location"]["path"], suite.string());
        EXPECT_EQ((*issue)["location"]["lines"]["begin"], lines.at(c["scene"]));
        fingerprints.insert((*issue)["fingerprint"]);
      }
  EXPECT_GT(terms, 1u);
  EXPECT_EQ(report.size(), terms);
  EXPECT_EQ(fingerprints.size(), terms) << "each issue its own fingerprint";

  const Result both =
      valo("suite " + suite.string() + " -o " + (dir / "both").string() + " -q", "GITLAB_CI=true GITHUB_ACTIONS=true");
  EXPECT_EQ(both.code, 2) << both.out;
  EXPECT_NE(both.out.find("GITHUB_ACTIONS and GITLAB_CI"), std::string::npos) << both.out;
  EXPECT_FALSE(fs::exists(dir / "both" / "results.json")) << "refused before anything ran";
  EXPECT_EQ(valo("suite " + suite.string() + " -o " + (dir / "bad").string() + " --ci jenkins").code, 2);
}

}  // namespace
