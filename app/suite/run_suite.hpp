#pragma once
// Running a suite (docs/suite.md): for each case of this shard, the realtime frame is rendered
// (once per realtime configuration), the reference taken from this run, the on-disk cache or a
// fresh ray-cast, the two compared, gated and checked against a baseline; images, maps and the
// metrics of each case are written under the output folder. Returns the results
// (suite_results.hpp); results.hpp writes them and the reports.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/suite/baseline.hpp"
#include "app/suite/suite_file.hpp"
#include "app/suite/suite_results.hpp"

namespace valo::suite {

// Where a run stands, after each case.
struct SuiteProgress {
  std::size_t done = 0, total = 0, failed = 0, errors = 0;
  double seconds = 0;  // since the run started
  std::string line;    // "[ 3/8] pass  CASE-ID"
};

struct RunOptions {
  std::filesystem::path output;
  std::filesystem::path cache;         // "": OUTPUT/cache
  int shard = 1, shards = 1;           // --shard K/N: the cases whose index is K−1 modulo N
  bool incremental = false;            // reuse a case of OUTPUT/results.json whose key is unchanged
  std::filesystem::path baselineFile;  // "": no baseline; a folder: a baseline store (baseline_store.hpp)
  bool allowNew = false;               // a baseline of another suite (or with none of this run's cases) is not an error
  std::vector<RegressTerm> regress;
  std::string today;  // YYYY-MM-DD the ignore regions' expiry is judged on; "": today (UTC)
  int jobs = 1;       // --jobs: groups of cases (those sharing a realtime frame) run at once
  // --retries: a group with a case that failed or could not run is run again, its frame rendered
  // again, up to this many more times; a case that then passes is flaky.
  int retries = 0;
  // References kept in memory for the later cases that need them, at most this many bytes; beyond
  // it, the least recently used are read back from the cache when needed (--reference-memory).
  std::size_t maxReferenceBytes = std::size_t(1) << 30;
  std::size_t maxPixels = std::size_t(64) << 20;
  std::size_t maxTriangles = 100'000'000;
  std::function<void(const SuiteProgress&)> progress;  // after each case; may be empty
  // Called now and then with the results of the cases done so far (complete = false), so that a
  // killed run leaves a results.json of its finished cases (writeCheckpoint); may be empty.
  std::function<void(const SuiteResults&)> checkpoint;
  std::function<void(const std::string&)> explain;  // each external command line before it runs; may be empty
};

SuiteResults runSuite(const Suite& suite, const RunOptions& options);

// The content address of a case's reference: scene content, camera size, lighting model,
// surface (and the tessellation for the technique surfaces) and the reference code.
std::string referenceKey(const SuiteCase& c);

}  // namespace valo::suite
