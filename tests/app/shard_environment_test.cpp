// --shard auto against each engine's documented variables: GitLab's CI_NODE_INDEX is 1-based,
// Buildkite's BUILDKITE_PARALLEL_JOB and Kubernetes' JOB_COMPLETION_INDEX 0-based, Slurm's task
// ids whatever the array's range and step say; conflicts and malformed values exit 2 by name.
#include <map>

#include <gtest/gtest.h>

#include "app/suite/shard_environment.hpp"
#include "scene/error.hpp"

namespace {

using valo::suite::shardFromEnvironment;
using Vars = std::map<std::string, std::string>;

valo::suite::Environment from(const Vars& vars) {
  return [vars](const std::string& name) -> std::optional<std::string> {
    const auto it = vars.find(name);
    return it == vars.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
}

std::string errorOf(const Vars& vars) {
  try {
    shardFromEnvironment(from(vars));
  } catch (const valo::scene::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ShardEnvironment, EachEngineMapsToKOfN) {
  struct Case {
    Vars vars;
    int k, n;
  };
  const std::vector<Case> cases = {
      {{}, 1, 1},
      {{{"VALO_SHARD", "3/8"}}, 3, 8},
      {{{"CI_NODE_INDEX", "2"}, {"CI_NODE_TOTAL", "4"}}, 2, 4},  // GitLab: 1-based
      {{{"BUILDKITE_PARALLEL_JOB", "0"}, {"BUILDKITE_PARALLEL_JOB_COUNT", "5"}}, 1, 5},
      {{{"BUILDKITE_PARALLEL_JOB", "4"}, {"BUILDKITE_PARALLEL_JOB_COUNT", "5"}}, 5, 5},
      {{{"JOB_COMPLETION_INDEX", "6"}, {"VALO_SHARD_COUNT", "7"}}, 7, 7},
      {{{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "3"}}, 1, 4},
      {{{"SLURM_ARRAY_TASK_ID", "12"}, {"SLURM_ARRAY_TASK_MIN", "10"}, {"SLURM_ARRAY_TASK_MAX", "13"}}, 3, 4},
      {{{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}, 4, 4},
      {{{"SLURM_ARRAY_TASK_ID", "4"},
        {"SLURM_ARRAY_TASK_MIN", "0"},
        {"SLURM_ARRAY_TASK_MAX", "6"},
        {"SLURM_ARRAY_TASK_STEP", "2"}},
       3,
       4},  // --array=0-6:2 is tasks 0, 2, 4, 6
  };
  for (const Case& c : cases) {
    const auto a = shardFromEnvironment(from(c.vars));
    std::string vars;
    for (const auto& [k, v] : c.vars) vars += k + "=" + v + " ";
    EXPECT_EQ(a.index, c.k) << vars;
    EXPECT_EQ(a.count, c.n) << vars;
    EXPECT_EQ(a.source.empty(), c.vars.empty()) << vars << a.source;
  }
}

TEST(ShardEnvironment, ConflictsAndMalformedValuesNameTheVariables) {
  const std::vector<std::pair<Vars, std::string>> cases = {
      {{{"VALO_SHARD", "1/2"}, {"CI_NODE_INDEX", "1"}, {"CI_NODE_TOTAL", "2"}}, "VALO_SHARD"},
      {{{"VALO_SHARD", "1/2"}, {"CI_NODE_INDEX", "1"}, {"CI_NODE_TOTAL", "2"}}, "CI_NODE_INDEX, CI_NODE_TOTAL"},
      {{{"JOB_COMPLETION_INDEX", "0"}, {"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "1"}},
       "more than one engine"},
      {{{"VALO_SHARD", "2"}}, "VALO_SHARD=2 is not K/N"},
      {{{"VALO_SHARD", "5/4"}}, "shard 5 of 4"},
      {{{"VALO_SHARD", "0/4"}}, "VALO_SHARD=0/4 is not K/N"},
      {{{"CI_NODE_INDEX", "3"}}, "CI_NODE_TOTAL is not set"},
      {{{"CI_NODE_INDEX", "x"}, {"CI_NODE_TOTAL", "4"}}, "CI_NODE_INDEX=x is not a whole number"},
      {{{"CI_NODE_INDEX", "0"}, {"CI_NODE_TOTAL", "4"}}, "CI_NODE_INDEX=0"},  // GitLab counts from 1
      {{{"BUILDKITE_PARALLEL_JOB", "5"}, {"BUILDKITE_PARALLEL_JOB_COUNT", "5"}}, "shard 6 of 5"},
      {{{"JOB_COMPLETION_INDEX", "2"}}, "VALO_SHARD_COUNT is not set"},
      {{{"VALO_SHARD_COUNT", "2"}}, "JOB_COMPLETION_INDEX is not set"},
      {{{"SLURM_ARRAY_TASK_ID", "2"}}, "without SLURM_ARRAY_TASK_MIN"},
      {{{"SLURM_ARRAY_TASK_ID", "3"},
        {"SLURM_ARRAY_TASK_MIN", "0"},
        {"SLURM_ARRAY_TASK_MAX", "6"},
        {"SLURM_ARRAY_TASK_STEP", "2"}},
       "not in the array"},
      {{{"SLURM_ARRAY_TASK_ID", "-1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}, "SLURM_ARRAY_TASK_ID=-1"},
  };
  for (const auto& [vars, expected] : cases) {
    const std::string e = errorOf(vars);
    EXPECT_NE(e.find(expected), std::string::npos) << "expected \"" << expected << "\" in: " << e;
    EXPECT_NE(e.find("--shard auto"), std::string::npos) << e;
  }
}

}  // namespace
