#pragma once
// A suite's results (schema valo.results/1, docs/suite.md and docs/results.schema.json) as typed
// values, with the one serializer and the one reader of their JSON. Everything that makes,
// merges, gates or reports results works on these types: a misspelt member is a compile error,
// and a damaged file is an error naming its line and member.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/suite/mismatch.hpp"
#include "compare/gate.hpp"
#include "compare/metrics.hpp"
#include "scene/enum_names.hpp"

namespace valo::suite {

inline constexpr const char* kResultsSchema = "valo.results/1";

// Flaky: it passed in one --retries attempt and not in another (CaseResult::attempts).
// KnownFail: it failed as an expectation of the suite says it does (expectation.hpp).
enum class CaseStatus : std::uint8_t { Pass, Fail, Error, Flaky, KnownFail };
inline constexpr scene::EnumNames<CaseStatus, 5> kCaseStatusNames{{{CaseStatus::Pass, "pass"},
                                                                   {CaseStatus::Fail, "fail"},
                                                                   {CaseStatus::Error, "error"},
                                                                   {CaseStatus::Flaky, "flaky"},
                                                                   {CaseStatus::KnownFail, "known-fail"}}};
// A status that fails the run: flaky cases are reported, not failing.
constexpr bool failsRun(CaseStatus s) { return s == CaseStatus::Fail || s == CaseStatus::Error; }

// Where a case's reference came from.
enum class ReferenceSource : std::uint8_t { Rendered, Cache, Run };
inline constexpr scene::EnumNames<ReferenceSource, 3> kReferenceSourceNames{
    {{ReferenceSource::Rendered, "rendered"}, {ReferenceSource::Cache, "cache"}, {ReferenceSource::Run, "run"}}};

struct ReferenceRecord {
  std::string key, name;
  ReferenceSource source = ReferenceSource::Rendered;
  std::string surface;
  double ms = 0;
  std::uint64_t leaks = 0;
  std::string exr, png;                       // relative to the output folder
  std::optional<std::string> cacheDiscarded;  // why a cache entry was not trusted
};

struct RealtimeRecord {
  std::string id;
  double ms = 0;  // median frame time
  std::map<std::string, double> stagesMs;
  int frames = 0;
  std::uint64_t triangles = 0, drawn = 0;
  std::string exr, png;
  std::string driver;  // what drew it (RasterStats::device), "external NAME" for a suite renderer
  std::string pixels;  // XXH3-128 of the frame's pixel values, which a rejected result is known by
};

// How an external renderer's run went (docs/external-renderers.md), error or not.
struct ExternalRun {
  std::string renderer;
  std::vector<std::string> argv;  // as run, placeholders filled in (of the last run)
  int samples = 1;                // runs meant, one a frame (ExternalRenderer::samples)
  std::optional<int> exitCode;    // nullopt: it was killed (timed out or by a signal)
  int signal = 0;
  bool timedOut = false;
  double seconds = 0;                  // of all the runs
  std::string stderrTail;              // the end of what it wrote to stderr
  bool coverageFromReference = false;  // its image had no A: the reference's coverage was used
};

// The maps and metrics a compared case wrote, relative to the output folder.
struct CaseOutputs {
  std::string heatmap, signedMap, strip, metrics;
  // The pixels left out of every metric, where there are any: an RGB PNG, black where judged,
  // purple (130, 80, 223) in a scene's ignore region, orange (255, 140, 0) where coverage is
  // ambiguous (the report's overlay, html_report.hpp).
  std::string ignored;
};

// One --regress term checked against the baseline's value of the same case.
struct RegressionResult {
  std::string term;
  std::optional<double> value, baseline;  // nullopt: missing (baseline: also for a new case)
  std::optional<double> change;           // relative change, when defined
  bool pass = false;
  std::string reason;
};

struct CaseResult {
  // What was run (suite_file.hpp's SuiteCase).
  std::size_t index = 0;
  std::string id, key, scene, sceneFile, technique, lighting, backend, interpolation;
  int tessellation = 0, width = 0, height = 0;
  std::string against, surface, gate;
  // How it went.
  bool incremental = false;  // kept from the previous run's results (--incremental)
  CaseStatus status = CaseStatus::Error;
  std::string error;  // status Error: what was thrown
  double seconds = 0;
  std::optional<ReferenceRecord> reference;
  std::optional<RealtimeRecord> realtime;
  std::optional<ExternalRun> external;  // the backend was a suite renderer
  // The comparison: present when the case was compared.
  std::optional<CaseOutputs> files;
  std::string coverage;
  // Shared and immutable once computed: a case's record is copied for each checkpoint, and the
  // metrics are three quarters of its size (4.9 KB inline).
  std::shared_ptr<const compare::Metrics> metrics;
  std::optional<compare::FlipSettings> flip;
  std::optional<compare::ErrorHistogram> histogram;  // of the interior
  std::vector<compare::GateResult> gates;
  // Against a baseline: the regressions checked and the case's status there ("new" when absent).
  std::optional<std::vector<RegressionResult>> regressions;
  std::string baselineStatus;
  // Against a baseline store: each approved record of the case, in the order they were tried,
  // with the regressions against it (the report's history of the case). Empty without a store.
  struct BaselineRecord {
    std::string file, driver;
    bool samePixels = false, pass = false;
    std::vector<RegressionResult> regressions;
  };
  std::vector<BaselineRecord> baselines;
  std::vector<std::string> failures;  // status Fail: each failed gate and regression
  std::vector<std::string> warnings;  // each warn: term that did not pass, or why it is flaky
  // Each run of the case when --retries ran it more than once, the last one last.
  struct Attempt {
    CaseStatus status = CaseStatus::Error;
    std::vector<std::string> failures;
    std::string error;
  };
  std::vector<Attempt> attempts;
  std::map<std::string, std::string> digests;  // file → XXH3-128 (results.hpp, FileDigests)
};

struct SuiteInfo {
  std::string name, file, hash;
  std::size_t cases = 0;  // in the whole suite, every shard's
  int frames = 1;
  std::map<std::string, std::string> scenes;  // name → content hash
  std::string caseKeys;                       // digest of every case's key
  std::vector<MismatchCheck> mismatchChecks;  // the suite's mismatch tests (valo merge judges them all)
};

struct BuildInfo {
  std::string version, code, referenceCode;
  std::string platform;  // where it ran: "linux-x86_64" (expectation.hpp, platformName)
};

struct Shard {
  int index = 1, count = 1;
};

struct BaselineInfo {
  std::string file, suite;
  std::vector<std::string> regress;
};

struct Summary {
  std::size_t cases = 0, passed = 0, failed = 0, errors = 0, unchanged = 0;
  std::size_t warned = 0;         // cases with a warning, of any status
  std::size_t flaky = 0;          // passed in one --retries attempt, not in another: also counted in `passed`
  std::size_t knownFailures = 0;  // failed as an expectation says: not in `passed`
  std::size_t mismatches = 0, mismatchesFailed = 0;  // mismatch tests judged, and failed or not judgeable
  struct {
    std::size_t rendered = 0, cache = 0, run = 0, cacheDiscarded = 0;
  } references;
};

struct SuiteResults {
  SuiteInfo suite;
  BuildInfo valo;
  std::vector<Shard> shards;
  std::string cache;
  double seconds = 0;
  std::optional<BaselineInfo> baseline;
  std::vector<CaseResult> cases;
  std::vector<MismatchResult> mismatches;  // the checks whose frames this run has (all, merged)
  Summary summary;
  bool complete = true;  // false: a checkpoint of a run still going (or killed), its finished cases only
};

nlohmann::json toJson(const SuiteResults& results);
nlohmann::json toJson(const CaseResult& c);
// Everything but the cases (an empty "cases").
nlohmann::json headerJson(const SuiteResults& results);

// results.json, atomically, one case at a time: the document of a large suite's results would
// take ten times the file's size in memory.
void writeResultsFile(const SuiteResults& results, const std::filesystem::path& file);

// Throws scene::InputError naming the file, line and member when `file` cannot be read, is not
// JSON, is not a valo.results/1 document or lacks what valo reads back.
SuiteResults readResults(const std::filesystem::path& file);

}  // namespace valo::suite
