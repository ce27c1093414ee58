// valo baseline approve OUTDIR --store DIR [--cases GLOB] [--changed-only] [--keep-earlier]
//                      [--level driver|platform|any]
// valo baseline reject OUTDIR --store DIR --note TEXT [--cases GLOB] [--level driver|platform|any]
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/suite/baseline_store.hpp"
#include "app/suite/ignore_region.hpp"
#include "app/suite/suite_results.hpp"

namespace valo::app {

Command addBaseline(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::string run, store, cases = "*", level = "driver", note;
    bool changedOnly = false, keepEarlier = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("baseline", "Approve a run's results into a baseline store, or reject them");
  sub->require_subcommand(1);
  const auto common = [&](CLI::App* cmd) {
    cmd->add_option("run", o->run, "A suite run's output folder (its results.json)")->required();
    cmd->add_option("--store", o->store, "The baseline store folder (valo suite --baseline DIR)")->required();
    cmd->add_option("--cases", o->cases, "Only the cases whose ids match this glob")->capture_default_str();
    cmd->add_option("--level", o->level,
                    "The store's level to write: driver (this platform and driver), platform, or any")
        ->check(oneOf(suite::kStoreLevelNames))
        ->capture_default_str();
  };
  CLI::App* approve = sub->add_subcommand("approve", "Make a run's results the approved baseline of its cases");
  common(approve);
  approve->add_flag("--changed-only", o->changedOnly,
                    "Only the cases that were new to the run's baseline or regressed against it");
  approve->add_flag("--keep-earlier", o->keepEarlier,
                    "Add to each case's approved results instead of replacing them (several may be accepted)");
  CLI::App* reject = sub->add_subcommand("reject", "Record a run's frames as known-bad: the same pixels fail again");
  common(reject);
  reject->add_option("--note", o->note, "Why the result is bad")->required();
  return {
      sub, [o, reject] {
        const suite::SuiteResults run = suite::readResults(std::filesystem::path(o->run) / "results.json");
        suite::ApproveOptions options;
        options.cases = o->cases;
        options.select = o->changedOnly ? suite::ApproveOptions::Select::Changed : suite::ApproveOptions::Select::All;
        options.keepEarlier = o->keepEarlier;
        options.level = named(suite::kStoreLevelNames, o->level);
        options.reject = reject->parsed();
        options.note = o->note;
        options.today = suite::todayUtc();
        const suite::ApproveResult r = suite::approve(run, o->store, options);
        fmt::print("valo baseline: {} {} cases into {}\n", options.reject ? "rejected" : "approved", r.cases, o->store);
        if (r.notRun) fmt::print("  {} chosen cases could not run: nothing of theirs to keep\n", r.notRun);
        for (const auto& file : r.written) fmt::print("  wrote {}\n", file.string());
        return int(kOk);
      }};
}

}  // namespace valo::app
