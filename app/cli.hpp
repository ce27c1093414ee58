#pragma once
// The subcommand table and the mapping of failures to exit codes:
// 0 ok, 1 a gate failed, 2 bad usage or bad input, 3 internal error.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/suite/baseline_store.hpp"
#include "app/suite/ci_output.hpp"
#include "app/suite/html_report.hpp"
#include "app/suite/run_suite.hpp"
#include "scene/enum_names.hpp"

namespace valo::app {

enum ExitCode : int { kOk = 0, kGateFailed = 1, kBadInput = 2, kInternalError = 3 };

// Options every subcommand understands.
struct GlobalOptions {
  std::string dataPath;  // --data-path DIR[:DIR]
  // --max-pixels: the largest image (rendered or read) valo accepts, so that a typo in a size
  // is an error rather than gigabytes of allocation (64 Mi pixels: 1 GiB of RGBA float).
  std::size_t maxPixels = std::size_t(64) << 20;
  // --max-triangles: the most triangles one frame may draw, checked before any is made.
  std::size_t maxTriangles = 100'000'000;
};

// A registered subcommand: its CLI11 parser and what runs when it was chosen.
struct Command {
  CLI::App* parser;
  std::function<int()> run;
};

// Each adds one subcommand to `app`.
Command addSceneInfo(CLI::App& app, const GlobalOptions& globals);
Command addDemo(CLI::App& app, const GlobalOptions& globals);
Command addReference(CLI::App& app, const GlobalOptions& globals);
Command addRaster(CLI::App& app, const GlobalOptions& globals);
Command addCompare(CLI::App& app, const GlobalOptions& globals);
Command addSuite(CLI::App& app, const GlobalOptions& globals);
Command addMerge(CLI::App& app, const GlobalOptions& globals);
Command addFigures(CLI::App& app, const GlobalOptions& globals);
Command addBench(CLI::App& app, const GlobalOptions& globals);
Command addStress(CLI::App& app, const GlobalOptions& globals);
Command addExport(CLI::App& app, const GlobalOptions& globals);
Command addCache(CLI::App& app, const GlobalOptions& globals);
Command addBaseline(CLI::App& app, const GlobalOptions& globals);

int run(int argc, char** argv);

// Option checks whose messages name the value (CLI::PositiveNumber prints double's whole range):
// a whole number >= 1, a finite number > 0, a finite number >= 0.
CLI::Validator countValidator();
CLI::Validator positiveValidator();
CLI::Validator nonNegativeValidator();

// An option that takes one of an enum's names (scene/enum_names.hpp): the check that lists them,
// and the value of a name the check let through.
template <class E, std::size_t N>
CLI::IsMember oneOf(const scene::EnumNames<E, N>& names) {
  return CLI::IsMember(scene::allNames(names));
}
template <class E, std::size_t N>
E named(const scene::EnumNames<E, N>& names, const std::string& name) {
  return scene::valueOf(names, name).value();
}

// --data DIR, else ./data when it has scenes, else the source tree's data/.
std::filesystem::path defaultDataDir(const std::string& option);

// Runs a suite file and writes its outputs (valo suite, valo demo); returns the exit code.
// How a run's outputs are written besides results.json: --self-contained, --ci.
struct SuiteOutputOptions {
  suite::ReportOptions report;
  suite::CiSystem ci = suite::CiSystem::None;
  // --baseline-update: approve into the --baseline store what the run found new (or changed).
  std::optional<suite::ApproveOptions::Select> baselineUpdate;
};

// `command` names the subcommand in what it prints.
int runSuiteFile(const std::string& file, suite::RunOptions options, const GlobalOptions& globals,
                 const char* command = "suite", const SuiteOutputOptions& outputs = {});
// valo suite's progress: a line per case, or a bar on a terminal.
std::function<void(const suite::SuiteProgress&)> suiteProgress();

}  // namespace valo::app
