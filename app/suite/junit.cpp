#include "app/suite/junit.hpp"

#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pugixml.hpp>

namespace valo::suite {

std::string junitXml(const SuiteResults& results) {
  const Summary& summary = results.summary;
  const std::string& suite = results.suite.name;
  double seconds = 0;
  for (const CaseResult& c : results.cases) seconds += c.seconds;

  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node suites = doc.append_child("testsuites");
  suites.append_attribute("name") = "valo";
  pugi::xml_node ts = suites.append_child("testsuite");
  std::size_t mismatchErrors = 0;
  for (const MismatchResult& m : results.mismatches) mismatchErrors += m.status == MismatchStatus::Error;
  for (pugi::xml_node n : {suites, ts}) {
    n.append_attribute("tests") = summary.cases + summary.mismatches;
    n.append_attribute("failures") = summary.failed + summary.mismatchesFailed - mismatchErrors;
    n.append_attribute("errors") = summary.errors + mismatchErrors;
    n.append_attribute("time") = fmt::format("{:.3f}", seconds).c_str();
  }
  ts.prepend_attribute("name") = suite.c_str();
  for (const CaseResult& c : results.cases) {
    pugi::xml_node tc = ts.append_child("testcase");
    tc.append_attribute("classname") = fmt::format("valo.{}.{}", suite, c.scene).c_str();
    tc.append_attribute("name") = c.id.c_str();
    tc.append_attribute("time") = fmt::format("{:.3f}", c.seconds).c_str();
    if (c.status == CaseStatus::Error) {
      pugi::xml_node e = tc.append_child("error");
      e.append_attribute("message") = c.error.c_str();
      e.append_child(pugi::node_pcdata).set_value(c.error.c_str());  // a renderer's stderr keeps its lines here
    } else if (c.status == CaseStatus::Fail) {
      pugi::xml_node f = tc.append_child("failure");
      f.append_attribute("message") = fmt::format("{}", fmt::join(c.failures, "; ")).c_str();
      f.append_attribute("type") = "gate";
      f.append_child(pugi::node_pcdata)
          .set_value(fmt::format("{}\ngate: {}\nfiles: {}\n", fmt::join(c.failures, "\n"), c.gate,
                                 c.files ? c.files->strip : "")
                         .c_str());
    } else if (c.status == CaseStatus::KnownFail) {
      // An expected failure is reported as skipped, as pytest reports xfail.
      tc.append_child("skipped").append_attribute("message") = fmt::format("{}", fmt::join(c.warnings, "; ")).c_str();
    } else if (c.status == CaseStatus::Flaky) {
      // Maven Surefire's rerun elements, which Jenkins and GitLab show as flaky: one for each
      // attempt that did not pass, in a test case that passed.
      for (const CaseResult::Attempt& a : c.attempts) {
        if (a.status == CaseStatus::Pass) continue;
        const bool error = a.status == CaseStatus::Error;
        const std::string message = error ? a.error : fmt::format("{}", fmt::join(a.failures, "; "));
        pugi::xml_node f = tc.append_child(error ? "flakyError" : "flakyFailure");
        f.append_attribute("message") = message.c_str();
        f.append_attribute("type") = error ? "error" : "gate";
      }
    }
    // JUnit has no warnings: they go to the case's output, which CI systems show beside it.
    if (!c.warnings.empty())
      tc.append_child("system-out")
          .append_child(pugi::node_pcdata)
          .set_value(fmt::format("warning: {}\n", fmt::join(c.warnings, "\nwarning: ")).c_str());
  }
  // Each mismatch test as a test case of its own.
  for (const MismatchResult& m : results.mismatches) {
    pugi::xml_node tc = ts.append_child("testcase");
    tc.append_attribute("classname") = fmt::format("valo.{}.must-differ", suite).c_str();
    tc.append_attribute("name") = m.check.id.c_str();
    tc.append_attribute("time") = "0";
    if (m.status == MismatchStatus::Error) {
      tc.append_child("error").append_attribute("message") = m.error.c_str();
    } else if (m.status == MismatchStatus::Fail) {
      std::vector<std::string> failed;
      for (const compare::GateResult& g : m.gates)
        if (!g.pass) failed.push_back(fmt::format("{}: {}", g.term, g.reason));
      pugi::xml_node f = tc.append_child("failure");
      f.append_attribute("message") =
          fmt::format("{} and {} do not differ enough: {}", m.check.a, m.check.b, fmt::join(failed, "; ")).c_str();
      f.append_attribute("type") = "mismatch";
    }
  }
  std::ostringstream out;
  doc.save(out, "  ");
  return out.str();
}

}  // namespace valo::suite
