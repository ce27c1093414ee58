#pragma once
// `--shard auto`: the shard a distributed engine assigned to this job, read from the variables it
// sets (docs/suite.md, "Shards on a CI fleet"), so that a matrix or an array needs no wiring:
//   VALO_SHARD=K/N (any engine; a GitHub Actions matrix passes it)
//   GitLab CI parallel jobs:       CI_NODE_INDEX (1-based), CI_NODE_TOTAL
//   Buildkite parallelism:         BUILDKITE_PARALLEL_JOB (0-based), BUILDKITE_PARALLEL_JOB_COUNT
//   Kubernetes Indexed Jobs:       JOB_COMPLETION_INDEX (0-based), with VALO_SHARD_COUNT
//   Slurm job arrays:              SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_MIN and _MAX, or _COUNT
//                                  (and _STEP when the array has one)
// More than one engine's variables, one without its partner, or a value that is not a number in
// range is bad input naming the variables.
#include <functional>
#include <optional>
#include <string>

namespace valo::suite {

struct ShardAssignment {
  int index = 1, count = 1;  // K of N, 1-based
  std::string source;        // "GitLab CI (CI_NODE_INDEX=2, CI_NODE_TOTAL=4)"; "" when no engine set one
};

using Environment = std::function<std::optional<std::string>(const std::string& name)>;

// The process's own environment.
Environment processEnvironment();

// Throws scene::InputError (exit 2) as above; no engine's variables: 1/1 with an empty source.
ShardAssignment shardFromEnvironment(const Environment& env);

}  // namespace valo::suite
