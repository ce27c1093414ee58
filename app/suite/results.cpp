#include "app/suite/results.hpp"

#include <fstream>

#include <fmt/format.h>

#include "app/suite/html_report.hpp"
#include "app/suite/junit.hpp"
#include "app/suite/summary_markdown.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::suite {

nlohmann::json readResults(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw scene::InputError(fmt::format("{}: cannot be read", file.string()));
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw scene::InputError(fmt::format("{}: not JSON", file.string()));
  if (!j.is_object() || j.value("schema", "") != kResultsSchema || !j.contains("cases") || !j["cases"].is_array())
    throw scene::InputError(fmt::format("{}: not a valo results file (expected schema \"{}\")", file.string(), kResultsSchema));
  return j;
}

std::vector<std::string> caseFiles(const nlohmann::json& entry) {
  std::vector<std::string> files;
  for (const char* part : {"reference", "realtime"})
    if (entry.contains(part))
      for (const char* f : {"exr", "png"}) files.push_back(entry[part].value(f, ""));
  if (entry.contains("files"))
    for (const auto& [k, f] : entry["files"].items()) files.push_back(f.is_string() ? f.get<std::string>() : "");
  return files;
}

nlohmann::json summarize(const nlohmann::json& cases) {
  std::size_t passed = 0, failed = 0, errors = 0, unchanged = 0, discarded = 0;
  std::map<std::string, std::size_t> sources;
  for (const auto& c : cases) {
    const std::string status = c.value("status", "error");
    (status == "pass" ? passed : status == "fail" ? failed : errors)++;
    if (c.value("incremental", false)) ++unchanged;
    else if (c.contains("reference")) {
      ++sources[c["reference"].value("source", "")];
      discarded += c["reference"].contains("cache_discarded");
    }
  }
  return {{"cases", cases.size()}, {"passed", passed}, {"failed", failed}, {"errors", errors},
          {"unchanged", unchanged},
          {"references", {{"rendered", sources["rendered"]}, {"cache", sources["cache"]}, {"run", sources["run"]},
                          {"cache_discarded", discarded}}}};
}

void writeSuiteOutputs(const nlohmann::json& results, const std::filesystem::path& output) {
  std::filesystem::create_directories(output / "report");
  scene::writeTextAtomically(output / "junit.xml", junitXml(results));
  scene::writeTextAtomically(output / "summary.md", summaryMarkdown(results));
  scene::writeTextAtomically(output / "report" / "index.html", htmlReport(results, output));
  // Last: an interrupted run leaves the previous results.json, which --incremental trusts.
  scene::writeTextAtomically(output / "results.json", results.dump(1) + "\n");
}

int exitCodeOf(const nlohmann::json& results) {
  const nlohmann::json& s = results["summary"];
  return s["failed"].get<std::size_t>() + s["errors"].get<std::size_t>() == 0 ? 0 : 1;
}

}  // namespace valo::suite
