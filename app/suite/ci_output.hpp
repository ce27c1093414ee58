#pragma once
// What a suite's results say in the CI system that runs it (docs/gating.md, "In the pull
// request"), besides junit.xml, which every CI reads:
//   GitHub Actions: error annotations (workflow commands on stdout), shown on the pull request
//     and the run, pointing at the suite file's scene entry; and a bounded Markdown summary
//     appended to $GITHUB_STEP_SUMMARY.
//   GitLab CI: a Code Quality report (OUTDIR/gl-code-quality-report.json, Code Climate's issue
//     format), shown in the merge request's widget once the job declares it as an artifact.
// `--ci auto` picks the system from its variables (GITHUB_ACTIONS, GITLAB_CI); both set is bad
// input naming them.
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "app/suite/shard_environment.hpp"
#include "app/suite/suite_results.hpp"

namespace valo::suite {

enum class CiSystem { None, GitHub, GitLab };

// `choice` is --ci: auto, github, gitlab or none.
CiSystem ciSystem(const std::string& choice, const Environment& env);

// Where each scene's entry starts in the suite file (scene name → 1-based line); empty for a
// merge, whose annotations then name the file alone.
using SceneLines = std::map<std::string, int>;

// GitHub shows at most 10 error annotations of a step: the first failing cases, one each (their
// failed terms, or the error), then one that counts the rest.
inline constexpr std::size_t kGitHubAnnotations = 10;
std::string githubAnnotations(const SuiteResults& results, const SceneLines& lines);

// GitHub's escaping of a workflow command's message, and of a property (file, title).
std::string githubEscapeData(const std::string& text);
std::string githubEscapeProperty(const std::string& text);

// The step summary: counts, failures by scene, technique and backend, the gate terms that failed
// most and the first kStepSummaryCases failing cases; small at any size of suite (GitHub allows
// 1 MiB a step). `report` is where the report lies, for the reader to open the artifact.
inline constexpr std::size_t kStepSummaryCases = 50;
std::string githubStepSummary(const SuiteResults& results, const std::string& report);

// One Code Climate issue per failed gate term, regression or error.
nlohmann::json gitlabCodeQuality(const SuiteResults& results, const SceneLines& lines);

// After the outputs are written: what `system` shows. GitHub: the annotations on stdout and the
// summary appended to $GITHUB_STEP_SUMMARY when set; GitLab: OUTDIR/gl-code-quality-report.json.
void writeCiOutput(CiSystem system, const SuiteResults& results, const SceneLines& lines,
                   const std::filesystem::path& output, const Environment& env);

}  // namespace valo::suite
