#include "app/suite/results.hpp"

#include <fstream>

#include <fmt/format.h>

#include "app/suite/content_hash.hpp"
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
  // What valo reads back (merge, baselines, --incremental), checked here so that a hand-edited
  // file is an error naming the member rather than a crash.
  const auto require = [&](bool ok, const char* what) {
    if (!ok) throw scene::InputError(fmt::format("{}: {} (docs/results.schema.json)", file.string(), what));
  };
  const auto isString = [](const nlohmann::json& o, const char* key) { return o.is_object() && o.contains(key) && o[key].is_string(); };
  require(j.contains("suite") && isString(j["suite"], "name"), "suite.name must be a string");
  for (const auto& c : j["cases"]) {
    require(isString(c, "id"), "every case needs a string id");
    for (const char* part : {"metrics", "reference", "realtime", "files", "digests"})
      require(!c.contains(part) || c[part].is_object(), "a case's metrics, reference, realtime, files and digests must be objects");
  }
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

const std::string& FileDigests::of(const std::string& file) {
  auto [it, added] = digests_.try_emplace(file);
  if (added && std::filesystem::is_regular_file(output_ / file)) {
    try {
      it->second = ContentHash().addFile(output_ / file).hex();
    } catch (const scene::InputError&) {
    }
  }
  return it->second;
}

std::optional<std::string> FileDigests::mismatch(const nlohmann::json& entry) {
  const nlohmann::json recorded = entry.value("digests", nlohmann::json::object());
  const std::vector<std::string> files = caseFiles(entry);
  if (files.empty() || !recorded.is_object() || recorded.empty()) return "(no digests)";
  for (const std::string& f : files)
    if (f.empty() || !recorded.contains(f) || !recorded[f].is_string() || recorded[f].get<std::string>() != of(f)) return f;
  return std::nullopt;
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
