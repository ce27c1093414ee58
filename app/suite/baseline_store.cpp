#include "app/suite/baseline_store.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <cctype>
#include <fstream>

#include <fmt/format.h>

#include "app/suite/results.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/json_reader.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

constexpr const char* kRejectedSchema = "valo.rejected/1";

std::vector<Rejection> readRejections(const fs::path& file) {
  std::vector<Rejection> out;
  if (!fs::exists(file)) return out;
  const auto doc = scene::JsonDocument::load(file);
  const scene::JsonNode root = doc->root();
  if (root.at("schema").string() != kRejectedSchema)
    root.at("schema").fail(fmt::format("expected \"{}\"", kRejectedSchema));
  const scene::JsonNode list = root.at("rejected");
  for (std::size_t i = 0, n = list.expectArray(); i < n; ++i) {
    const scene::JsonNode r = list[i];
    out.push_back({r.at("case").string(), r.at("pixels").string(), r.at("note").string(), r.at("date").string()});
  }
  return out;
}

void writeRejections(const std::vector<Rejection>& rejections, const fs::path& file) {
  nlohmann::json j = {{"schema", kRejectedSchema}, {"rejected", nlohmann::json::array()}};
  for (const Rejection& r : rejections)
    j["rejected"].push_back({{"case", r.caseId}, {"pixels", r.pixels}, {"note", r.note}, {"date", r.date}});
  fs::create_directories(file.parent_path());
  scene::writeTextAtomically(file, j.dump(1) + "\n");
}

// A case is new when the baseline it was judged against did not hold it; changed when new or
// it regressed against it.
bool isNew(const CaseResult& c) { return c.baselineStatus.empty() || c.baselineStatus == "new"; }
bool changed(const CaseResult& c) {
  return isNew(c) || (c.regressions && std::any_of(c.regressions->begin(), c.regressions->end(),
                                                   [](const RegressionResult& r) { return !r.pass; }));
}

}  // namespace

std::string driverSlug(const std::string& driver) {
  std::string out;
  for (const char ch : driver) {
    if (std::isalnum(static_cast<unsigned char>(ch)))
      out += char(std::tolower(static_cast<unsigned char>(ch)));
    else if (!out.empty() && out.back() != '-')
      out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "unknown" : out;
}

fs::path levelFolder(StoreLevel level, const std::string& platform, const std::string& driver) {
  if (level == StoreLevel::Any) return {};
  if (level == StoreLevel::Platform) return platform;
  return fs::path(platform) / driverSlug(driver);
}

const BaselineStore::Level& BaselineStore::level(const fs::path& folder) {
  const std::lock_guard lock(mutex_);
  if (const auto it = levels_.find(folder); it != levels_.end()) return it->second;
  Level level;
  const fs::path results = dir_ / folder / "results.json";
  if (fs::exists(results))
    for (CaseResult& c : readResults(results).cases) level.cases.emplace(c.id, std::move(c));
  level.rejections = readRejections(dir_ / folder / "rejected.json");
  return levels_.emplace(folder, std::move(level)).first->second;
}

BaselineStore::Found BaselineStore::find(const std::string& caseId, const std::string& platform,
                                         const std::string& driver) {
  for (StoreLevel l : {StoreLevel::Driver, StoreLevel::Platform, StoreLevel::Any}) {
    const fs::path folder = levelFolder(l, platform, driver);
    const Level& at = level(folder);
    const auto [first, last] = at.cases.equal_range(caseId);
    if (first == last) continue;
    Found found;
    found.file = dir_ / folder / "results.json";
    for (auto it = first; it != last; ++it) found.positives.push_back(it->second);
    return found;
  }
  return {};
}

std::optional<Rejection> BaselineStore::rejected(const std::string& caseId, const std::string& platform,
                                                 const std::string& driver, const std::string& pixels) {
  if (pixels.empty()) return std::nullopt;
  for (StoreLevel l : {StoreLevel::Driver, StoreLevel::Platform, StoreLevel::Any})
    for (const Rejection& r : level(levelFolder(l, platform, driver)).rejections)
      if (r.caseId == caseId && r.pixels == pixels) return r;
  return std::nullopt;
}

ApproveResult approve(const SuiteResults& run, const fs::path& store, const ApproveOptions& options) {
  if (options.reject && options.note.find_first_not_of(" \t") == std::string::npos)
    throw scene::InputError("valo baseline reject: --note must say why the result is bad");
  // The chosen cases, by the level folder they go to.
  std::map<fs::path, std::vector<const CaseResult*>> byFolder;
  std::size_t matched = 0;
  ApproveResult result;
  for (const CaseResult& c : run.cases) {
    if (fnmatch(options.cases.c_str(), c.id.c_str(), 0) != 0) continue;
    ++matched;
    using Select = ApproveOptions::Select;
    if ((options.select == Select::Changed && !changed(c)) || (options.select == Select::Missing && !isNew(c)))
      continue;
    if (!c.metrics || !c.realtime) {
      ++result.notRun;
      continue;
    }
    byFolder[levelFolder(options.level, run.valo.platform, c.realtime->driver)].push_back(&c);
  }
  if (matched == 0) throw scene::InputError(fmt::format("--cases {}: no case of the run matches", options.cases));
  for (const auto& [folder, cases] : byFolder) {
    const fs::path dir = store / folder;
    result.cases += cases.size();
    if (options.reject) {
      std::vector<Rejection> rejections = readRejections(dir / "rejected.json");
      for (const CaseResult* c : cases) rejections.push_back({c->id, c->realtime->pixels, options.note, options.today});
      writeRejections(rejections, dir / "rejected.json");
      result.written.push_back(dir / "rejected.json");
      continue;
    }
    // The level's results: its earlier records, less those the approval replaces, then the new.
    SuiteResults level = run;
    level.cases.clear();
    level.mismatches.clear();
    level.baseline.reset();
    if (fs::exists(dir / "results.json")) {
      for (CaseResult& c : readResults(dir / "results.json").cases) {
        const bool replaced =
            std::any_of(cases.begin(), cases.end(), [&](const CaseResult* n) { return n->id == c.id; });
        if (options.keepEarlier || !replaced) level.cases.push_back(std::move(c));
      }
    }
    for (const CaseResult* c : cases) {
      CaseResult record = *c;
      record.regressions.reset();  // what it was judged against is not part of what is approved
      record.baselineStatus.clear();
      level.cases.push_back(std::move(record));
    }
    level.summary = summarize(level.cases);
    fs::create_directories(dir);
    writeResultsFile(level, dir / "results.json");
    result.written.push_back(dir / "results.json");
  }
  return result;
}

}  // namespace valo::suite
