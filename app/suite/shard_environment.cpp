#include "app/suite/shard_environment.hpp"

#include <cstdlib>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/frame_options.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace {

constexpr int kMaxShards = 1 << 20;

[[noreturn]] void bad(const std::string& why) {
  throw scene::InputError("--shard auto: " + why + " (or pass --shard K/N)");
}

// One engine's reading of the environment: which variables mark it, and the shard they give.
struct Engine {
  const char* name;
  std::vector<const char*> markers;  // any of them set means this engine assigned the shard
  std::function<ShardAssignment(const Environment&)> read;
};

int number(const Environment& env, const char* name, int min, int max) {
  const std::optional<std::string> v = env(name);
  if (!v) bad(fmt::format("{} is not set", name));
  const auto n = app::parseInteger(*v, min, max);
  if (!n) bad(fmt::format("{}={} is not a whole number in {}..{}", name, *v, min, max));
  return *n;
}

ShardAssignment checked(int index, int count, std::string source) {
  if (index < 1 || index > count) bad(fmt::format("{} gives shard {} of {}", source, index, count));
  return {index, count, std::move(source)};
}

// "K of N" from a 0-based index variable and a count variable.
ShardAssignment zeroBased(const Environment& env, const char* engine, const char* indexName, const char* countName) {
  const int count = number(env, countName, 1, kMaxShards), index = number(env, indexName, 0, kMaxShards);
  return checked(index + 1, count, fmt::format("{} ({}={}, {}={})", engine, indexName, index, countName, count));
}

ShardAssignment slurm(const Environment& env) {
  const int id = number(env, "SLURM_ARRAY_TASK_ID", 0, 1 << 30);
  const int step = env("SLURM_ARRAY_TASK_STEP") ? number(env, "SLURM_ARRAY_TASK_STEP", 1, 1 << 30) : 1;
  const bool range = env("SLURM_ARRAY_TASK_MIN") && env("SLURM_ARRAY_TASK_MAX");
  if (!range && !env("SLURM_ARRAY_TASK_COUNT"))
    bad("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_MAX or SLURM_ARRAY_TASK_COUNT");
  const int min = env("SLURM_ARRAY_TASK_MIN") ? number(env, "SLURM_ARRAY_TASK_MIN", 0, 1 << 30) : 0;
  const int count = env("SLURM_ARRAY_TASK_COUNT")
                        ? number(env, "SLURM_ARRAY_TASK_COUNT", 1, kMaxShards)
                        : (number(env, "SLURM_ARRAY_TASK_MAX", min, 1 << 30) - min) / step + 1;
  if (id < min || (id - min) % step != 0)
    bad(fmt::format("SLURM_ARRAY_TASK_ID={} is not in the array from SLURM_ARRAY_TASK_MIN={} by {}", id, min, step));
  return checked((id - min) / step + 1, count,
                 fmt::format("Slurm job array (SLURM_ARRAY_TASK_ID={}, {} tasks from {})", id, count, min));
}

const std::vector<Engine>& engines() {
  static const std::vector<Engine> list = {
      {"valo",
       {"VALO_SHARD"},
       [](const Environment& env) {
         const std::string v = *env("VALO_SHARD");
         const auto slash = v.find('/');
         const auto k = app::parseInteger(std::string_view(v).substr(0, slash), 1, kMaxShards);
         const auto n = slash == std::string::npos
                            ? std::nullopt
                            : app::parseInteger(std::string_view(v).substr(slash + 1), 1, kMaxShards);
         if (!k || !n) bad(fmt::format("VALO_SHARD={} is not K/N", v));
         return checked(*k, *n, fmt::format("VALO_SHARD={}", v));
       }},
      {"GitLab CI",
       {"CI_NODE_INDEX", "CI_NODE_TOTAL"},
       [](const Environment& env) {
         const int total = number(env, "CI_NODE_TOTAL", 1, kMaxShards),
                   index = number(env, "CI_NODE_INDEX", 1, kMaxShards);
         return checked(index, total, fmt::format("GitLab CI (CI_NODE_INDEX={}, CI_NODE_TOTAL={})", index, total));
       }},
      {"Buildkite",
       {"BUILDKITE_PARALLEL_JOB", "BUILDKITE_PARALLEL_JOB_COUNT"},
       [](const Environment& env) {
         return zeroBased(env, "Buildkite", "BUILDKITE_PARALLEL_JOB", "BUILDKITE_PARALLEL_JOB_COUNT");
       }},
      {"a Kubernetes Indexed Job",
       {"JOB_COMPLETION_INDEX", "VALO_SHARD_COUNT"},
       [](const Environment& env) {
         return zeroBased(env, "Kubernetes Indexed Job", "JOB_COMPLETION_INDEX", "VALO_SHARD_COUNT");
       }},
      {"a Slurm job array", {"SLURM_ARRAY_TASK_ID"}, slurm},
  };
  return list;
}

}  // namespace

Environment processEnvironment() {
  return [](const std::string& name) -> std::optional<std::string> {
    const char* v = std::getenv(name.c_str());
    return v ? std::optional<std::string>(v) : std::nullopt;
  };
}

ShardAssignment shardFromEnvironment(const Environment& env) {
  std::vector<const Engine*> set;
  std::vector<std::string> seen;
  for (const Engine& e : engines()) {
    std::vector<std::string> found;
    for (const char* m : e.markers)
      if (env(m)) found.push_back(m);
    if (found.empty()) continue;
    set.push_back(&e);
    seen.push_back(fmt::format("{} ({})", e.name, fmt::join(found, ", ")));
  }
  if (set.size() > 1)
    bad(fmt::format("more than one engine set a shard: {}; unset all but one", fmt::join(seen, " and ")));
  if (set.empty()) return {};
  return set.front()->read(env);
}

}  // namespace valo::suite
