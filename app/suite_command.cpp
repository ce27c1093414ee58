// valo suite SUITE.json -o OUTDIR [--shard K/N] [--baseline OLD/results.json] [--regress M:TOL]...
//            [--cache DIR] [--incremental] [--explain] [--jobs N] [--retries N] [--reference-memory SIZE]
//            [--self-contained] [--ci auto|github|gitlab|none]
// valo merge OUTDIR... -o OUTDIR [--self-contained] [--ci auto|github|gitlab|none]
#include <unistd.h>

#include <cstdio>

#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "app/progress_bar.hpp"
#include "app/suite/merge.hpp"
#include "app/suite/reference_cache.hpp"
#include "app/suite/results.hpp"
#include "app/suite/run_suite.hpp"
#include "app/suite/shard_environment.hpp"
#include "scene/error.hpp"

namespace valo::app {
namespace {

// "K/N" with 1 ≤ K ≤ N.
void parseShard(const std::string& text, int& k, int& n) {
  const auto slash = text.find('/');
  const auto kk = parseInteger(std::string_view(text).substr(0, slash), 1, 1 << 20);
  const auto nn =
      slash == std::string::npos ? std::nullopt : parseInteger(std::string_view(text).substr(slash + 1), 1, 1 << 20);
  if (kk && nn && *kk <= *nn) {
    k = *kk, n = *nn;
    return;
  }
  throw scene::InputError(fmt::format("--shard: expected K/N with 1 <= K <= N (got \"{}\")", text));
}

void printOutcome(const char* command, const suite::SuiteResults& results, const std::filesystem::path& out) {
  const suite::Summary& s = results.summary;
  fmt::print(
      "valo {}: {} cases, {} passed{}, {} failed, {} could not run{}; references {} rendered, {} cached, {} reused\n",
      command, s.cases, s.passed, s.flaky ? fmt::format(" ({} flaky)", s.flaky) : "", s.failed, s.errors,
      s.warned ? fmt::format(", {} with warnings", s.warned) : "", s.references.rendered, s.references.cache,
      s.references.run);
  for (const suite::CaseResult& c : results.cases) {
    const char* status = nameOf(suite::kCaseStatusNames, c.status);
    if (c.status == suite::CaseStatus::Error) fmt::print("  {} {}: {}\n", status, c.id, c.error);
    for (const std::string& f : c.failures) fmt::print("  {} {}: {}\n", status, c.id, f);
    for (const std::string& w : c.warnings) fmt::print("  warn {}: {}\n", c.id, w);
  }
  for (const suite::MismatchResult& m : results.mismatches) {
    if (m.status == suite::MismatchStatus::Pass) continue;
    std::string why = m.error;
    for (const compare::GateResult& g : m.gates)
      if (!g.pass) why += fmt::format("{}{}: {}", why.empty() ? "" : "; ", g.term, g.reason);
    fmt::print("  {} {}: {} and {} must differ: {}\n", m.status == suite::MismatchStatus::Fail ? "fail" : "error",
               m.check.id, m.check.a, m.check.b, why);
  }
  if (s.mismatches) fmt::print("valo {}: {} mismatch tests, {} failed\n", command, s.mismatches, s.mismatchesFailed);
  fmt::print("valo {}: report {}\n", command, (out / "report" / "index.html").string());
}

// The options of what a run writes besides results.json, as the command line gives them.
struct OutputFlags {
  bool selfContained = false;
  std::string pixels = "failed", ci = "auto";
};

void addOutputOptions(CLI::App& sub, OutputFlags& flags) {
  sub.add_flag("--self-contained", flags.selfContained,
               "The report as one file with every image inlined (for small suites; default: images and data "
               "beside it)");
  sub.add_option("--report-pixels", flags.pixels,
                 "Cases whose float values the report holds, for the diff viewer's values, exposure and next "
                 "largest error: failed (those that did not pass, the first 100), all, none")
      ->check(CLI::IsMember({"failed", "all", "none"}))
      ->capture_default_str();
  sub.add_option("--ci", flags.ci,
                 "What to show in the CI system: github (annotations, step summary), gitlab (Code Quality "
                 "report), none; auto: from GITHUB_ACTIONS or GITLAB_CI")
      ->check(CLI::IsMember({"auto", "github", "gitlab", "none"}))
      ->capture_default_str();
}

SuiteOutputOptions outputOptions(const OutputFlags& flags) {
  SuiteOutputOptions o;
  o.report.selfContained = flags.selfContained;
  o.report.pixels = *scene::valueOf(suite::kReportPixelsNames, flags.pixels);  // checked by CLI11
  o.ci = suite::ciSystem(flags.ci, suite::processEnvironment());
  return o;
}

}  // namespace

// One line per case, or on a terminal a bar with the failures so far and the time left.
std::function<void(const suite::SuiteProgress&)> suiteProgress() {
  if (!isatty(fileno(stdout))) return [](const suite::SuiteProgress& p) { fmt::print("  {}\n", p.line); };
  return [](const suite::SuiteProgress& p) {
    const double left = p.done ? p.seconds / double(p.done) * double(p.total - p.done) : 0;
    progressBar(p.done, p.total,
                fmt::format("{} failed, {} errors, {}:{:02} left", p.failed, p.errors, int(left) / 60, int(left) % 60));
  };
}

int runSuiteFile(const std::string& file, suite::RunOptions options, const GlobalOptions& globals, const char* command,
                 const SuiteOutputOptions& outputs) {
  const suite::Suite s = suite::loadSuite(file, scene::DataPath::fromEnvironment(globals.dataPath));
  // A run killed midway leaves results.json of its finished cases (complete: false).
  options.checkpoint = [&options](const suite::SuiteResults& partial) {
    suite::writeCheckpoint(partial, options.output);
  };
  const suite::SuiteResults results = suite::runSuite(s, options);
  suite::writeSuiteOutputs(results, options.output, outputs.report);
  printOutcome(command, results, options.output);
  suite::SceneLines lines;
  for (const auto& scene : s.scenes) lines[scene->name] = scene->line;
  suite::writeCiOutput(outputs.ci, results, lines, options.output, suite::processEnvironment());
  if (outputs.baselineUpdate) {
    suite::ApproveOptions approve;
    approve.select = *outputs.baselineUpdate;
    approve.today = suite::todayUtc();
    const suite::ApproveResult r = suite::approve(results, options.baselineFile, approve);
    if (r.cases)
      fmt::print("valo {}: approved {} cases into the baseline store {}\n", command, r.cases,
                 options.baselineFile.string());
  }
  return suite::exitCodeOf(results);
}

Command addSuite(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string file, output, shard = "1/1", baseline, cache, referenceMemory = "1G";
    std::vector<std::string> regress;
    std::string baselineUpdate;
    bool incremental = false, quiet = false, allowNew = false, explain = false;
    OutputFlags out;
    int jobs = 1;
    int retries = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("suite", "Run a suite of cases: render, compare, gate, report");
  sub->add_option("suite", o->file, "Suite file")->required();
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--shard", o->shard,
                  "Run shard K of N (K/N): the cases whose index is K-1 modulo N; auto: from the CI engine's "
                  "environment (docs/suite.md)")
      ->capture_default_str();
  sub->add_option("--baseline", o->baseline, "An earlier results.json to gate regressions against");
  sub->add_option("--regress", o->regress,
                  "METRIC:TOLERANCE that may not get worse than the baseline, e.g. interior.rmse:5%");
  sub->add_flag("--allow-new", o->allowNew, "Accept a baseline of another suite (its cases are judged as new)");
  sub->add_option("--baseline-update", o->baselineUpdate,
                  "After the run, approve into the --baseline store the cases new to it (missing), or those new or "
                  "regressed (changed)")
      ->check(CLI::IsMember({"missing", "changed"}));
  sub->add_option("--cache", o->cache, "Reference cache folder (default: OUTDIR/cache)");
  sub->add_flag("--incremental", o->incremental, "Keep the results of cases whose inputs and code are unchanged");
  sub->add_flag("-q,--quiet", o->quiet, "No line per case");
  sub->add_option("--jobs", o->jobs,
                  "Cases run at once (each frame's cases together; the renderers thread on their own too)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  sub->add_option("--retries", o->retries,
                  "Run a frame whose cases failed or could not run again, up to N more times: a case that passes "
                  "in one attempt and not in another is flaky (reported, not failing)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  sub->add_option("--reference-memory", o->referenceMemory,
                  "References kept in memory for later cases, at most this much (K, M, G); beyond it the least "
                  "recently used are read back from the cache")
      ->capture_default_str();
  sub->add_flag("--explain", o->explain, "Print each external renderer's command line before it runs");
  addOutputOptions(*sub, o->out);
  return {sub, [o, &globals] {
            SuiteOutputOptions outputs = outputOptions(o->out);
            suite::RunOptions options;
            options.output = o->output;
            options.cache = o->cache;
            if (o->shard == "auto") {
              const suite::ShardAssignment a = suite::shardFromEnvironment(suite::processEnvironment());
              options.shard = a.index, options.shards = a.count;
              if (!o->quiet)
                fmt::print("valo suite: shard {}/{} {}\n", a.index, a.count,
                           a.source.empty() ? "(no engine set a shard: every case)" : "from " + a.source);
            } else {
              parseShard(o->shard, options.shard, options.shards);
            }
            options.incremental = o->incremental;
            options.jobs = o->jobs;
            options.retries = o->retries;
            const auto referenceBytes = suite::parseSize(o->referenceMemory);
            if (!referenceBytes)
              throw scene::InputError(fmt::format("--reference-memory: expected a size such as 512M or 2G (got \"{}\")",
                                                  o->referenceMemory));
            options.maxReferenceBytes = *referenceBytes;
            options.baselineFile = o->baseline;
            if (!o->baselineUpdate.empty()) {
              if (o->baseline.empty()) throw scene::InputError("--baseline-update needs --baseline STORE (a folder)");
              if (std::filesystem::exists(o->baseline) && !std::filesystem::is_directory(o->baseline))
                throw scene::InputError(
                    fmt::format("--baseline-update: --baseline {} is a results file, not a store folder", o->baseline));
              std::filesystem::create_directories(o->baseline);  // the first run makes the store
              outputs.baselineUpdate = o->baselineUpdate == "missing" ? suite::ApproveOptions::Select::Missing
                                                                      : suite::ApproveOptions::Select::Changed;
            }
            options.allowNew = o->allowNew;
            if (!o->regress.empty() && o->baseline.empty()) throw scene::InputError("--regress needs --baseline");
            for (const std::string& r : o->regress) options.regress.push_back(suite::parseRegress(r));
            if (!o->baseline.empty() && options.regress.empty())
              options.regress.push_back(suite::parseRegress("interior.rmse:5%"));
            options.maxPixels = globals.maxPixels;
            options.maxTriangles = globals.maxTriangles;
            if (!o->quiet) options.progress = suiteProgress();
            if (o->explain) options.explain = [](const std::string& line) { fmt::print("  {}\n", line); };
            return runSuiteFile(o->file, options, globals, "suite", outputs);
          }};
}

Command addMerge(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::vector<std::string> inputs;
    std::string output;
    OutputFlags out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("merge", "Merge shard outputs into one results.json, junit.xml and report");
  sub->add_option("inputs", o->inputs, "Shard output folders")->required();
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  addOutputOptions(*sub, o->out);
  return {sub, [o] {
            const SuiteOutputOptions outputs = outputOptions(o->out);
            std::vector<std::filesystem::path> inputs(o->inputs.begin(), o->inputs.end());
            const suite::SuiteResults results = suite::mergeShards(inputs, o->output);
            suite::writeSuiteOutputs(results, o->output, outputs.report);
            printOutcome("merge", results, o->output);
            // The suite file is not read again: the annotations name it without a line.
            suite::writeCiOutput(outputs.ci, results, {}, o->output, suite::processEnvironment());
            return suite::exitCodeOf(results);
          }};
}

}  // namespace valo::app
