// examples/distributed/ run as GitHub Actions, a Kubernetes Indexed Job and a Slurm array would
// run them (tests/app/run_distributed_examples.py): every case once across the shards, the merge
// equal to the unsharded run.
#include <fstream>

#include <gtest/gtest.h>

#include "tests/app/run_valo.hpp"

namespace {

TEST(DistributedExamples, EachEnginesShardsCoverEveryCaseOnceAndMergeToTheUnshardedRun) {
  const std::filesystem::path dir = valo::test::scratchPath("distributed");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "small.json") << R"({"name": "small", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "tessellations": [8, 32], "sizes": ["96x72"],
                 "gates": {"same": "interior.p999<1e-4", "exact": "interior.rmse<0.2"}},
    "scenes": [{"scene": ")" << VALO_DATA_DIR
                                    << R"(/scenes/thesis-sphere.json"}]})";
  const valo::test::Result r =
      valo::test::run("VALO_DATA_PATH=" + std::string(VALO_SHARED_MESHES) + " /usr/bin/python3 " + VALO_SOURCE_DIR +
                      "/tests/app/run_distributed_examples.py " + VALO_EXECUTABLE + " " + VALO_SOURCE_DIR + " " +
                      (dir / "run").string() + " " + (dir / "small.json").string() + " 2>&1");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* engine : {"GitHub Actions: 4 shards, 8 cases", "Kubernetes Indexed Job: 4 shards, 8 cases",
                             "Slurm job array: 4 shards, 8 cases"})
    EXPECT_NE(r.out.find(engine), std::string::npos) << r.out;
}

// No engine's variables from the machine running the test.
const std::string kCleanEnvironment =
    "env -u VALO_SHARD -u VALO_SHARD_COUNT -u CI_NODE_INDEX -u CI_NODE_TOTAL -u BUILDKITE_PARALLEL_JOB "
    "-u BUILDKITE_PARALLEL_JOB_COUNT -u JOB_COMPLETION_INDEX -u SLURM_ARRAY_TASK_ID -u SLURM_ARRAY_TASK_MIN "
    "-u SLURM_ARRAY_TASK_MAX -u SLURM_ARRAY_TASK_COUNT -u SLURM_ARRAY_TASK_STEP ";

// --shard auto through the executable: the engine's variables choose the cases, and two engines
// at once are refused by name.
TEST(DistributedExamples, ShardAutoReadsTheEnginesVariables) {
  const std::filesystem::path dir = valo::test::scratchPath("shard-auto");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "small.json") << R"({"name": "small", "frames": 1,
    "defaults": {"techniques": ["flat", "phong"], "sizes": ["64x48"]},
    "scenes": [{"scene": ")" << VALO_DATA_DIR
                                    << R"(/scenes/thesis-sphere.json"}]})";
  const std::string suite = (dir / "small.json").string();
  const valo::test::Result r =
      valo::test::valo("suite " + suite + " -o " + (dir / "b").string() + " --shard auto",
                       kCleanEnvironment + "BUILDKITE_PARALLEL_JOB=1 BUILDKITE_PARALLEL_JOB_COUNT=2");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("shard 2/2 from Buildkite (BUILDKITE_PARALLEL_JOB=1, BUILDKITE_PARALLEL_JOB_COUNT=2)"),
            std::string::npos)
      << r.out;
  const valo::test::Result both =
      valo::test::valo("suite " + suite + " -o " + (dir / "c").string() + " --shard auto",
                       kCleanEnvironment + "VALO_SHARD=1/2 SLURM_ARRAY_TASK_ID=0 SLURM_ARRAY_TASK_COUNT=2");
  EXPECT_EQ(both.code, 2) << both.out;
  EXPECT_NE(both.out.find("VALO_SHARD"), std::string::npos) << both.out;
  EXPECT_NE(both.out.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << both.out;
}

}  // namespace
