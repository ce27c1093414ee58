#include "app/suite/merge.hpp"

#include <algorithm>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "app/output_paths.hpp"
#include "app/suite/results.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

// A shard's file into the merged output, atomically: a hard link where both are on one
// filesystem (valo replaces files by renaming, never writes into one, so the shard and the merge
// cannot change each other's), else a copy.
void bring(const fs::path& shard, const std::string& file, const fs::path& output) {
  const fs::path from = shard / file, to = output / file;
  if (!fs::exists(from)) throw scene::InputError(fmt::format("{}: {} is missing", shard.string(), file));
  if (fs::exists(to) && fs::equivalent(from, to)) return;
  fs::create_directories(to.parent_path());
  scene::writeAtomically(to, [&](const fs::path& tmp) {
    std::error_code linked;
    fs::create_hard_link(from, tmp, linked);
    if (linked) fs::copy_file(from, tmp, fs::copy_options::overwrite_existing);
  });
}

}  // namespace

SuiteResults mergeShards(const std::vector<fs::path>& inputs, const fs::path& output) {
  if (inputs.empty()) throw scene::InputError("valo merge: no shard folders given");
  for (const fs::path& dir : inputs)
    if (app::sameFile(dir, output))
      throw scene::InputError(
          fmt::format("-o {}: is the shard folder {}; merge into a folder of its own", output.string(), dir.string()));
  std::optional<SuiteResults> merged;
  std::vector<CaseResult> cases;
  std::vector<Shard> shards;
  std::set<int> seen;
  std::set<std::string> ids;
  std::set<std::string> copied;  // files already in the output (a reference is named by many cases)
  int count = 0;
  double seconds = 0;
  for (const fs::path& dir : inputs) {
    SuiteResults r = readResults(dir / "results.json");
    if (!r.complete)
      throw scene::InputError(
          fmt::format("{}: its run did not finish ({} of its cases done); run the shard again "
                      "(--incremental keeps what it finished)",
                      dir.string(), r.cases.size()));
    if (!merged) {
      merged = r;
    } else {
      if (r.suite.hash != merged->suite.hash)
        throw scene::InputError(fmt::format("{}: ran a different suite file than {} ({} vs {})", dir.string(),
                                            inputs.front().string(), r.suite.file, merged->suite.file));
      if (r.valo.code != merged->valo.code)
        throw scene::InputError(
            fmt::format("{}: made by a different valo build than {}", dir.string(), inputs.front().string()));
      // The same suite file can name scenes whose content changed between two shards' runs.
      for (const auto& [name, hash] : r.suite.scenes)
        if (const auto ours = merged->suite.scenes.find(name);
            ours != merged->suite.scenes.end() && ours->second != hash)
          throw scene::InputError(
              fmt::format("{}: scene {} was rendered from different content than in {} (hash {} vs {})", dir.string(),
                          name, inputs.front().string(), hash, ours->second));
      if (r.suite.caseKeys != merged->suite.caseKeys || r.suite.caseKeys.empty())
        throw scene::InputError(
            fmt::format("{}: its cases' keys differ from {}'s (a scene, mesh or valo build changed "
                        "between the shards' runs)",
                        dir.string(), inputs.front().string()));
    }
    for (const Shard& s : r.shards) {
      if (count && s.count != count)
        throw scene::InputError(
            fmt::format("{}: shard {}/{} does not match the others' count {}", dir.string(), s.index, s.count, count));
      count = s.count;
      if (!seen.insert(s.index).second)
        throw scene::InputError(fmt::format("{}: shard {}/{} is given twice", dir.string(), s.index, s.count));
      shards.push_back(s);
    }
    seconds += r.seconds;
    FileDigests digests(dir);
    for (CaseResult& c : r.cases) {
      if (!ids.insert(c.id).second)
        throw scene::InputError(fmt::format("{}: case {} is in two shards", dir.string(), c.id));
      // A shard folder written into after its results.json (a later, interrupted run) holds
      // files its results do not describe.
      if (c.status != CaseStatus::Error)
        if (const auto bad = digests.mismatch(c))
          throw scene::InputError(
              fmt::format("{}: case {}: {} is not the file its results.json describes (changed since the run)",
                          dir.string(), c.id, *bad));
      for (const std::string& f : caseFiles(c))
        if (copied.insert(f).second) bring(dir, f, output);
      cases.push_back(std::move(c));
    }
  }
  std::string missing;
  for (int k = 1; k <= count; ++k)
    if (!seen.count(k)) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, count);
  if (!missing.empty()) throw scene::InputError(fmt::format("valo merge: shard {} not given", missing));

  std::sort(cases.begin(), cases.end(), [](const CaseResult& a, const CaseResult& b) { return a.index < b.index; });
  std::sort(shards.begin(), shards.end(), [](const Shard& a, const Shard& b) { return a.index < b.index; });
  merged->cases = std::move(cases);
  merged->shards = std::move(shards);
  merged->seconds = seconds;
  // Every mismatch test, now that every shard's frames are here.
  std::set<std::string> frames;
  for (const MismatchCheck& c : merged->suite.mismatchChecks) frames.insert({c.a, c.b});
  merged->mismatches = checkMismatches(merged->suite.mismatchChecks, output, frames);
  merged->summary = summarize(merged->cases, merged->mismatches);
  return *merged;
}

}  // namespace valo::suite
