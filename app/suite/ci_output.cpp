#include "app/suite/ci_output.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "app/suite/content_hash.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace {

bool isTrue(const Environment& env, const char* name) { return env(name).value_or("") == "true"; }

// What failed in a case, one line per term (the error for a case that could not run).
std::vector<std::string> whatFailed(const CaseResult& c) {
  if (c.status == CaseStatus::Error) return {"could not run: " + c.error};
  return c.failures;
}

// The terms alone, as the gate names them ("interior.rmse<0.15"; "regression interior.rmse:5%").
std::vector<std::string> failedTerms(const CaseResult& c) {
  std::vector<std::string> terms;
  for (const compare::GateResult& g : c.gates)
    if (!g.pass) terms.push_back(g.term);
  if (c.regressions)
    for (const RegressionResult& r : *c.regressions)
      if (!r.pass) terms.push_back("regression " + r.term);
  return terms;
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (const std::string& p : parts) {
    if (!out.empty()) out += separator;
    out += p;
  }
  return out;
}

int lineOf(const SceneLines& lines, const CaseResult& c) {
  const auto it = lines.find(c.scene);
  return it == lines.end() ? 0 : it->second;
}

}  // namespace

CiSystem ciSystem(const std::string& choice, const Environment& env) {
  if (choice == "github") return CiSystem::GitHub;
  if (choice == "gitlab") return CiSystem::GitLab;
  if (choice == "none") return CiSystem::None;
  const bool github = isTrue(env, "GITHUB_ACTIONS"), gitlab = isTrue(env, "GITLAB_CI");
  if (github && gitlab)
    throw scene::InputError(
        "--ci auto: both GITHUB_ACTIONS and GITLAB_CI are \"true\"; say which with --ci github or --ci gitlab");
  return github ? CiSystem::GitHub : gitlab ? CiSystem::GitLab : CiSystem::None;
}

// As GitHub's toolkit escapes them (actions/toolkit, packages/core/src/command.ts).
std::string githubEscapeData(const std::string& text) {
  std::string out;
  for (const char ch : text) out += ch == '%' ? "%25" : ch == '\r' ? "%0D" : ch == '\n' ? "%0A" : std::string(1, ch);
  return out;
}

std::string githubEscapeProperty(const std::string& text) {
  std::string out;
  for (const char ch : githubEscapeData(text)) out += ch == ':' ? "%3A" : ch == ',' ? "%2C" : std::string(1, ch);
  return out;
}

// A warning annotation for each case with warnings (GitHub shows ten a step, as errors).
std::string githubWarnings(const SuiteResults& results, const SceneLines& lines, const std::string& file) {
  std::string out;
  std::size_t shown = 0;
  for (const CaseResult& c : results.cases) {
    if (c.warnings.empty() || ++shown > kGitHubAnnotations) continue;
    const int line = lineOf(lines, c);
    out += fmt::format("::warning file={}{},title={}::{}\n", file, line ? fmt::format(",line={}", line) : "",
                       githubEscapeProperty(fmt::format("valo warn {}", c.id)),
                       githubEscapeData(joined(c.warnings, "\n")));
  }
  return out;
}

std::string githubAnnotations(const SuiteResults& results, const SceneLines& lines) {
  std::vector<const CaseResult*> failing;
  for (const CaseResult& c : results.cases)
    if (failsRun(c.status)) failing.push_back(&c);
  const Summary& s = results.summary;
  const std::string file = githubEscapeProperty(results.suite.file);
  const std::string warnings = githubWarnings(results, lines, file);
  std::string mismatches;  // each failed mismatch test, beside the cases
  for (const MismatchResult& m : results.mismatches)
    if (m.status != MismatchStatus::Pass)
      mismatches += fmt::format(
          "::error file={},title={}::{}\n", file, githubEscapeProperty(fmt::format("valo must-differ {}", m.check.id)),
          githubEscapeData(fmt::format("{} and {} must differ by {}", m.check.a, m.check.b, m.check.gate)));
  if (failing.empty() && mismatches.empty())
    return warnings + fmt::format("::notice file={},title={}::{}\n", file,
                                  githubEscapeProperty(fmt::format("valo suite {}: passed", results.suite.name)),
                                  githubEscapeData(fmt::format("{} cases passed", s.cases)));
  // The last annotation counts the cases that have none of their own.
  const std::size_t shown = failing.size() <= kGitHubAnnotations ? failing.size() : kGitHubAnnotations - 1;
  std::string out;
  for (std::size_t i = 0; i < shown; ++i) {
    const CaseResult& c = *failing[i];
    const int line = lineOf(lines, c);
    out += fmt::format("::error file={}{},title={}::{}\n", file, line ? fmt::format(",line={}", line) : "",
                       githubEscapeProperty(fmt::format("valo {} {}", nameOf(kCaseStatusNames, c.status), c.id)),
                       githubEscapeData(joined(whatFailed(c), "\n")));
  }
  if (shown < failing.size())
    out += fmt::format("::error file={},title={}::{}\n", file,
                       githubEscapeProperty(fmt::format("valo suite {}: FAILED", results.suite.name)),
                       githubEscapeData(fmt::format(
                           "{} more cases failed or could not run ({} failed, {} could not run of {}): see the "
                           "step summary and the report",
                           failing.size() - shown, s.failed, s.errors, s.cases)));
  return out + mismatches + warnings;
}

std::string githubStepSummary(const SuiteResults& results, const std::string& report) {
  const Summary& s = results.summary;
  std::string md = fmt::format("## valo suite `{}`: {}\n\n", results.suite.name,
                               s.failed + s.errors + s.mismatchesFailed == 0 ? "passed" : "**FAILED**");
  md += fmt::format("{} cases: {} passed, {} failed, {} could not run. Report: `{}` (in the job's artifact).\n\n",
                    s.cases, s.passed, s.failed, s.errors, report);
  if (s.warned) md += fmt::format("{} cases have warnings (warn: terms, or flaky).\n\n", s.warned);
  if (s.mismatchesFailed)
    md += fmt::format("{} of {} mismatch tests failed (see the summary.md of the run).\n\n", s.mismatchesFailed,
                      s.mismatches);
  if (s.failed + s.errors == 0) return md;

  // Failures by each part of the matrix, the parts with most first (as the report's summary).
  struct Count {
    std::size_t cases = 0, failed = 0, errors = 0;
  };
  const std::pair<const char*, std::string CaseResult::*> parts[] = {
      {"scene", &CaseResult::scene}, {"technique", &CaseResult::technique}, {"backend", &CaseResult::backend}};
  for (const auto& [title, member] : parts) {
    std::map<std::string, Count> counts;
    for (const CaseResult& c : results.cases) {
      Count& n = counts[c.*member];
      ++n.cases;
      n.failed += c.status == CaseStatus::Fail;
      n.errors += c.status == CaseStatus::Error;
    }
    std::vector<std::pair<std::string, Count>> rows(counts.begin(), counts.end());
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      return a.second.failed + a.second.errors > b.second.failed + b.second.errors;
    });
    md += fmt::format("| {} | cases | failed | could not run |\n|---|---|---|---|\n", title);
    for (std::size_t i = 0; i < std::min<std::size_t>(rows.size(), 10); ++i)
      md += fmt::format("| `{}` | {} | {} | {} |\n", rows[i].first, rows[i].second.cases, rows[i].second.failed,
                        rows[i].second.errors);
    md += "\n";
  }
  std::map<std::string, std::size_t> terms;
  for (const CaseResult& c : results.cases)
    for (const std::string& t : failedTerms(c)) ++terms[t];
  std::vector<std::pair<std::string, std::size_t>> byCount(terms.begin(), terms.end());
  std::stable_sort(byCount.begin(), byCount.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  if (!byCount.empty()) {
    md += "| failed gate term | cases |\n|---|---|\n";
    for (std::size_t i = 0; i < std::min<std::size_t>(byCount.size(), 10); ++i)
      md += fmt::format("| `{}` | {} |\n", byCount[i].first, byCount[i].second);
    md += "\n";
  }

  md += "| case | what failed |\n|---|---|\n";
  std::size_t listed = 0, failing = 0;
  for (const CaseResult& c : results.cases) {
    if (!failsRun(c.status)) continue;
    if (++failing > kStepSummaryCases) continue;
    ++listed;
    std::vector<std::string> what = whatFailed(c);
    // A renderer's stderr may hold '|' and newlines: a table cell holds neither.
    for (std::string& w : what) {
      std::replace(w.begin(), w.end(), '\n', ' ');
      std::replace(w.begin(), w.end(), '|', '/');
    }
    md += fmt::format("| `{}` | {} |\n", c.id, joined(what, "<br>"));
  }
  if (failing > listed) md += fmt::format("\n… and {} more: the report lists every case.\n", failing - listed);
  return md;
}

nlohmann::json gitlabCodeQuality(const SuiteResults& results, const SceneLines& lines) {
  nlohmann::json issues = nlohmann::json::array();
  const auto issue = [&](const CaseResult& c, const std::string& term, const std::string& what, const char* check,
                         const char* severity) {
    issues.push_back(
        {{"description", fmt::format("valo {}: {}", c.id, what)},
         {"check_name", check},
         // Stable across runs for one case and term, so GitLab tracks it from one
         // merge request's pipeline to the next.
         {"fingerprint", ContentHash().add("valo.codequality/1").add(c.id).add(term).hex()},
         {"severity", severity},
         {"location", {{"path", results.suite.file}, {"lines", {{"begin", std::max(1, lineOf(lines, c))}}}}}});
  };
  for (const CaseResult& c : results.cases) {
    for (const std::string& w : c.warnings) issue(c, "warn " + w.substr(0, w.find(" (value")), w, "valo.warn", "minor");
    if (!failsRun(c.status)) continue;
    // One issue per failed term (the failures list them in the same order), or the error.
    const std::vector<std::string> what = whatFailed(c);
    const std::vector<std::string> terms =
        c.status == CaseStatus::Error ? std::vector<std::string>{"error"} : failedTerms(c);
    for (std::size_t k = 0; k < what.size(); ++k) {
      const bool error = c.status == CaseStatus::Error;
      issue(c, k < terms.size() ? terms[k] : what[k], what[k], error ? "valo.error" : "valo.gate",
            error ? "critical" : "major");
    }
  }
  return issues;
}

void writeCiOutput(CiSystem system, const SuiteResults& results, const SceneLines& lines,
                   const std::filesystem::path& output, const Environment& env) {
  if (system == CiSystem::GitHub) {
    fmt::print("{}", githubAnnotations(results, lines));
    if (const auto summary = env("GITHUB_STEP_SUMMARY"); summary && !summary->empty()) {
      // GitHub's file, which each step appends to: not replaced, appended.
      std::ofstream out(*summary, std::ios::app);
      out << githubStepSummary(results, (output / "report" / "index.html").string()) << "\n";
      if (!out) throw scene::InputError(fmt::format("GITHUB_STEP_SUMMARY={}: cannot write", *summary));
    }
    std::fflush(stdout);
  } else if (system == CiSystem::GitLab) {
    scene::writeTextAtomically(output / "gl-code-quality-report.json",
                               gitlabCodeQuality(results, lines).dump(1) + "\n");
  }
}

}  // namespace valo::suite
