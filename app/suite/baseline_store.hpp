#pragma once
// A baseline store (docs/gating.md, "Baselines by configuration"): a folder of approved results,
// one results.json per configuration, so that a run on llvmpipe is judged against what was
// approved on llvmpipe and a run on a GPU against that GPU. A case's configuration is the
// platform valo ran on and the driver that drew its frame (RealtimeRecord::driver). Its baseline
// is the first level of a fallback chain that holds the case, as Chromium's baselines fall back:
//   STORE/PLATFORM/DRIVER/results.json, then STORE/PLATFORM/results.json, then STORE/results.json.
// A level may hold several approved records of one case (Skia Gold's multiple positives): the
// case's regressions pass when they pass against any of them. A level's rejected.json lists
// known-bad frames (Gold's negatives): a case whose frame has those very pixels fails.

#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "app/suite/suite_results.hpp"
#include "scene/enum_names.hpp"

namespace valo::suite {

enum class StoreLevel : std::uint8_t { Driver, Platform, Any };
inline constexpr scene::EnumNames<StoreLevel, 3> kStoreLevelNames{
    {{StoreLevel::Driver, "driver"}, {StoreLevel::Platform, "platform"}, {StoreLevel::Any, "any"}}};

// A driver's name as a folder: lowercase letters and digits, other runs of characters as '-'
// ("4.5 (Core Profile) Mesa 22.3.6 / llvmpipe (LLVM 15.0.6, 256 bits)" →
// "4-5-core-profile-mesa-22-3-6-llvmpipe-llvm-15-0-6-256-bits").
std::string driverSlug(const std::string& driver);

// The folder of one level of the chain, relative to the store.
std::filesystem::path levelFolder(StoreLevel level, const std::string& platform, const std::string& driver);

struct Rejection {
  std::string caseId, pixels, note, date;  // pixels: RealtimeRecord::pixels
};

class BaselineStore {
 public:
  explicit BaselineStore(std::filesystem::path dir) : dir_(std::move(dir)) {}

  struct Found {
    std::vector<CaseResult> positives;  // empty: the case is new to the store
    std::filesystem::path file;         // the level's results.json it was found in
  };
  // Safe to call from the --jobs workers: each level is read once, when first needed.
  Found find(const std::string& caseId, const std::string& platform, const std::string& driver);
  // The rejection of a case's frame, if one of the chain's levels holds it.
  std::optional<Rejection> rejected(const std::string& caseId, const std::string& platform, const std::string& driver,
                                    const std::string& pixels);

 private:
  struct Level {
    std::multimap<std::string, CaseResult> cases;
    std::vector<Rejection> rejections;
  };
  const Level& level(const std::filesystem::path& folder);

  std::filesystem::path dir_;
  std::mutex mutex_;
  std::map<std::filesystem::path, Level> levels_;
};

// valo baseline approve|reject (docs/gating.md): what of a run's results goes into a store.
struct ApproveOptions {
  std::string cases = "*";  // a glob over case ids
  // Of those, every one; those new to the baseline the run was judged against or that regressed
  // against it (--changed-only, --baseline-update changed); or the new ones alone (missing).
  enum class Select : std::uint8_t { All, Changed, Missing } select = Select::All;
  bool keepEarlier = false;  // add to the case's approved records instead of replacing them
  StoreLevel level = StoreLevel::Driver;
  bool reject = false;  // record the frames as known-bad instead
  std::string note;     // why (required to reject)
  std::string today;    // the date a rejection records
};

struct ApproveResult {
  std::size_t cases = 0;                       // approved or rejected
  std::size_t notRun = 0;                      // chosen, but could not run: nothing to approve
  std::vector<std::filesystem::path> written;  // the store's files changed
};

// Cases that could not run have nothing to approve and are counted apart. Throws
// scene::InputError when no case of the run matches the glob, or a rejection has no note.
ApproveResult approve(const SuiteResults& run, const std::filesystem::path& store, const ApproveOptions& options);

}  // namespace valo::suite
