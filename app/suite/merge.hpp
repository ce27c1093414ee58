#pragma once
// `valo merge`: the outputs of a suite's shards (--shard K/N) into one results.json, junit.xml,
// summary.md and report, with every case's files copied over. The shards must come from the same
// suite file and the same valo, and together hold each shard 1..N exactly once.
#include <filesystem>
#include <vector>

#include "app/suite/suite_results.hpp"

namespace valo::suite {

// Throws scene::InputError naming the folder and the problem.
SuiteResults mergeShards(const std::vector<std::filesystem::path>& inputs, const std::filesystem::path& output);

}  // namespace valo::suite
