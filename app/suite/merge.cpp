#include "app/suite/merge.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "app/output_paths.hpp"
#include "app/suite/results.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
nlohmann::json mergeShards(const std::vector<fs::path>& inputs, const fs::path& output) {
  if (inputs.empty()) throw scene::InputError("valo merge: no shard folders given");
  for (const fs::path& dir : inputs)
    if (app::sameFile(dir, output))
      throw scene::InputError(fmt::format("-o {}: is the shard folder {}; merge into a folder of its own", output.string(), dir.string()));
  nlohmann::json merged, cases = nlohmann::json::array(), shards = nlohmann::json::array();
  std::set<int> seen;
  std::set<std::string> ids;
  int count = 0;
  double seconds = 0;
  for (const fs::path& dir : inputs) {
    const nlohmann::json r = readResults(dir / "results.json");
    const auto member = [&](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
      if (!o.is_object() || !o.contains(key))
        throw scene::InputError(fmt::format("{}: results.json has no {} (made by valo suite?)", dir.string(), key));
      return o[key];
    };
    member(member(r, "suite"), "hash"), member(member(r, "valo"), "code");
    for (const auto& s : member(r, "shards"))
      if (!s.is_object() || !s.contains("index") || !s["index"].is_number_integer() || !s.contains("count") || !s["count"].is_number_integer())
        throw scene::InputError(fmt::format("{}: results.json: each shard needs an integer index and count", dir.string()));
    if (merged.is_null()) {
      merged = r;
    } else {
      if (r["suite"]["hash"] != merged["suite"]["hash"])
        throw scene::InputError(fmt::format("{}: ran a different suite file than {} ({} vs {})", dir.string(),
                                            inputs.front().string(), r["suite"]["file"].get<std::string>(),
                                            merged["suite"]["file"].get<std::string>()));
      if (r["valo"]["code"] != merged["valo"]["code"])
        throw scene::InputError(fmt::format("{}: made by a different valo build than {}", dir.string(), inputs.front().string()));
      // The same suite file can name scenes whose content changed between two shards' runs.
      const nlohmann::json scenes = merged["suite"].value("scenes", nlohmann::json::object()),
                           theirs = r["suite"].value("scenes", nlohmann::json::object());
      for (const auto& [name, hash] : theirs.items())
        if (scenes.contains(name) && scenes[name] != hash)
          throw scene::InputError(fmt::format("{}: scene {} was rendered from different content than in {} (hash {} vs {})",
                                              dir.string(), name, inputs.front().string(), hash.get<std::string>(),
                                              scenes[name].get<std::string>()));
      if (r["suite"].value("case_keys", "") != merged["suite"].value("case_keys", "") ||
          r["suite"].value("case_keys", "").empty())
        throw scene::InputError(fmt::format("{}: its cases' keys differ from {}'s (a scene, mesh or valo build changed "
                                            "between the shards' runs)", dir.string(), inputs.front().string()));
    }
    for (const auto& s : r["shards"]) {
      const int index = s["index"], n = s["count"];
      if (count && n != count)
        throw scene::InputError(fmt::format("{}: shard {}/{} does not match the others' count {}", dir.string(), index, n, count));
      count = n;
      if (!seen.insert(index).second)
        throw scene::InputError(fmt::format("{}: shard {}/{} is given twice", dir.string(), index, n));
      shards.push_back(s);
    }
    seconds += r.value("seconds", 0.0);
    FileDigests digests(dir);
    for (const auto& c : r["cases"]) {
      if (!ids.insert(c["id"].get<std::string>()).second)
        throw scene::InputError(fmt::format("{}: case {} is in two shards", dir.string(), c["id"].get<std::string>()));
      // A shard folder written into after its results.json (a later, interrupted run) holds
      // files its results do not describe.
      if (c.value("status", "") != "error")
        if (const auto bad = digests.mismatch(c))
          throw scene::InputError(fmt::format("{}: case {}: {} is not the file its results.json describes (changed since the run)",
                                              dir.string(), c["id"].get<std::string>(), *bad));
      for (const std::string& f : caseFiles(c)) {
        const fs::path from = dir / f, to = output / f;
        if (!fs::exists(from)) throw scene::InputError(fmt::format("{}: {} is missing", dir.string(), f));
        if (fs::exists(to) && fs::equivalent(from, to)) continue;
        fs::create_directories(to.parent_path());
        scene::writeAtomically(to, [&](const fs::path& tmp) { fs::copy_file(from, tmp, fs::copy_options::overwrite_existing); });
      }
      cases.push_back(c);
    }
  }
  std::string missing;
  for (int k = 1; k <= count; ++k)
    if (!seen.count(k)) missing += fmt::format("{}{}/{}", missing.empty() ? "" : ", ", k, count);
  if (!missing.empty()) throw scene::InputError(fmt::format("valo merge: shard {} not given", missing));

  std::sort(cases.begin(), cases.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  std::sort(shards.begin(), shards.end(), [](const auto& a, const auto& b) { return a["index"] < b["index"]; });
  merged["cases"] = cases;
  merged["shards"] = shards;
  merged["seconds"] = seconds;
  merged["summary"] = summarize(merged["cases"]);
  return merged;
}

}  // namespace valo::suite
