#include "app/suite/suite_results.hpp"

#include <fstream>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/json_reader.hpp"

namespace valo::suite {
namespace {

using compare::jsonNumber;
using scene::JsonNode;

constexpr int kMaxInt = std::numeric_limits<int>::max();

std::vector<std::string> readStrings(const JsonNode& node) {
  std::vector<std::string> strings;
  for (std::size_t i = 0, n = node.expectArray(); i < n; ++i) strings.push_back(node[i].string());
  return strings;
}

std::map<std::string, std::string> readStringMap(const JsonNode& node) {
  std::map<std::string, std::string> map;
  for (const std::string& key : node.keys()) map[key] = node.at(key).string();
  return map;
}

nlohmann::json toJson(const ReferenceRecord& r) {
  nlohmann::json j = {{"key", r.key},         {"name", r.name}, {"source", nameOf(kReferenceSourceNames, r.source)},
                      {"surface", r.surface}, {"ms", r.ms},     {"leaks", r.leaks},
                      {"exr", r.exr},         {"png", r.png}};
  if (r.cacheDiscarded) j["cache_discarded"] = *r.cacheDiscarded;
  return j;
}

ReferenceRecord readReference(const JsonNode& n) {
  ReferenceRecord r;
  r.key = n.at("key").string();
  r.name = n.at("name").string();
  r.source = n.at("source").choice(kReferenceSourceNames);
  r.surface = n.at("surface").string();
  r.ms = n.at("ms").number();
  r.leaks = n.at("leaks").count();
  r.exr = n.at("exr").string();
  r.png = n.at("png").string();
  if (const auto d = n.find("cache_discarded")) r.cacheDiscarded = d->string();
  return r;
}

nlohmann::json toJson(const RealtimeRecord& r) {
  return {{"id", r.id},
          {"ms", r.ms},
          {"stages_ms", r.stagesMs},
          {"frames", r.frames},
          {"triangles", r.triangles},
          {"drawn", r.drawn},
          {"exr", r.exr},
          {"png", r.png},
          {"driver", r.driver},
          {"pixels", r.pixels}};
}

nlohmann::json toJson(const ExternalRun& r) {
  nlohmann::json j = {{"renderer", r.renderer},
                      {"argv", r.argv},
                      {"samples", r.samples},
                      {"exit_code", r.exitCode ? nlohmann::json(*r.exitCode) : nlohmann::json()},
                      {"signal", r.signal},
                      {"timed_out", r.timedOut},
                      {"seconds", r.seconds},
                      {"stderr_tail", r.stderrTail},
                      {"coverage_from_reference", r.coverageFromReference}};
  return j;
}

ExternalRun readExternal(const JsonNode& n) {
  ExternalRun r;
  r.renderer = n.at("renderer").string();
  const JsonNode argv = n.at("argv");
  for (std::size_t i = 0, count = argv.expectArray(); i < count; ++i) r.argv.push_back(argv[i].string());
  if (const auto s = n.find("samples")) r.samples = s->integer(1, 1000);
  if (const JsonNode code = n.at("exit_code"); !code.json().is_null()) r.exitCode = code.integer(0, 255);
  r.signal = n.at("signal").integer(0, 1024);
  r.timedOut = n.at("timed_out").boolean();
  r.seconds = n.at("seconds").number();
  r.stderrTail = n.at("stderr_tail").string();
  r.coverageFromReference = n.at("coverage_from_reference").boolean();
  return r;
}

RealtimeRecord readRealtime(const JsonNode& n) {
  RealtimeRecord r;
  r.id = n.at("id").string();
  r.ms = n.at("ms").number();
  const JsonNode stages = n.at("stages_ms");
  for (const std::string& stage : stages.keys()) r.stagesMs[stage] = stages.at(stage).number();
  r.frames = n.at("frames").integer(1, kMaxInt);
  r.triangles = n.at("triangles").count();
  r.drawn = n.at("drawn").count();
  r.exr = n.at("exr").string();
  r.png = n.at("png").string();
  if (const auto d = n.find("driver")) r.driver = d->string();
  if (const auto p = n.find("pixels")) r.pixels = p->string();
  return r;
}

nlohmann::json toJson(const CaseOutputs& f) {
  nlohmann::json j = {{"heatmap", f.heatmap}, {"signed", f.signedMap}, {"strip", f.strip}, {"metrics", f.metrics}};
  if (!f.ignored.empty()) j["ignored"] = f.ignored;
  return j;
}

CaseOutputs readOutputs(const JsonNode& n) {
  CaseOutputs f{n.at("heatmap").string(), n.at("signed").string(), n.at("strip").string(), n.at("metrics").string(),
                ""};
  if (const auto i = n.find("ignored")) f.ignored = i->string();
  return f;
}

nlohmann::json toJson(const RegressionResult& r) {
  return {{"term", r.term},
          {"value", jsonNumber(r.value)},
          {"baseline", jsonNumber(r.baseline)},
          {"change", jsonNumber(r.change)},
          {"pass", r.pass},
          {"reason", r.reason}};
}

RegressionResult readRegression(const JsonNode& n) {
  RegressionResult r;
  r.term = n.at("term").string();
  r.value = compare::readOptionalNumber(n.at("value"));
  if (const auto b = n.find("baseline")) r.baseline = compare::readOptionalNumber(*b);
  if (const auto c = n.find("change")) r.change = compare::readOptionalNumber(*c);
  r.pass = n.at("pass").boolean();
  if (const auto reason = n.find("reason")) r.reason = reason->string();
  return r;
}

CaseResult readCase(const JsonNode& n) {
  CaseResult c;
  c.index = n.at("index").count();
  c.id = n.at("id").string();
  c.key = n.at("key").string();
  c.scene = n.at("scene").string();
  c.sceneFile = n.at("scene_file").string();
  c.technique = n.at("technique").string();
  c.lighting = n.at("lighting").string();
  c.backend = n.at("backend").string();
  c.interpolation = n.at("interpolation").string();
  c.tessellation = n.at("tessellation").integer(0, kMaxInt);
  c.width = n.at("width").integer(1, kMaxInt);
  c.height = n.at("height").integer(1, kMaxInt);
  c.against = n.at("against").string();
  c.surface = n.at("surface").string();
  c.gate = n.at("gate").string();
  c.incremental = n.at("incremental").boolean();
  c.status = n.at("status").choice(kCaseStatusNames);
  if (const auto s = n.find("seconds")) c.seconds = s->number();
  if (c.status == CaseStatus::Error) c.error = n.at("error").string();
  if (const auto r = n.find("reference")) c.reference = readReference(*r);
  if (const auto r = n.find("realtime")) c.realtime = readRealtime(*r);
  if (const auto e = n.find("external")) c.external = readExternal(*e);
  if (const auto f = n.find("files")) c.files = readOutputs(*f);
  if (const auto m = n.find("metrics")) {
    c.metrics = std::make_shared<const compare::Metrics>(compare::readMetrics(*m));
    c.coverage = n.at("coverage").string();
    c.gates = compare::readGateResults(n.at("gates"));
  }
  if (const auto f = n.find("flip")) c.flip = compare::readFlipSettings(*f);
  if (const auto h = n.find("histogram")) c.histogram = compare::readErrorHistogram(*h);
  if (const auto regressions = n.find("regressions")) {
    c.regressions.emplace();
    for (std::size_t i = 0, count = regressions->expectArray(); i < count; ++i)
      c.regressions->push_back(readRegression((*regressions)[i]));
    c.baselineStatus = n.at("baseline_status").string();
  }
  if (const auto baselines = n.find("baselines"))
    for (std::size_t i = 0, count = baselines->expectArray(); i < count; ++i) {
      const JsonNode b = (*baselines)[i];
      CaseResult::BaselineRecord& record = c.baselines.emplace_back();
      record.file = b.at("file").string();
      record.driver = b.at("driver").string();
      record.samePixels = b.at("same_pixels").boolean();
      record.pass = b.at("pass").boolean();
      const JsonNode regressions = b.at("regressions");
      for (std::size_t k = 0, terms = regressions.expectArray(); k < terms; ++k)
        record.regressions.push_back(readRegression(regressions[k]));
    }
  if (const auto attempts = n.find("attempts"))
    for (std::size_t i = 0, count = attempts->expectArray(); i < count; ++i) {
      const JsonNode a = (*attempts)[i];
      CaseResult::Attempt& attempt = c.attempts.emplace_back();
      attempt.status = a.at("status").choice(kCaseStatusNames);
      if (const auto f = a.find("failures")) attempt.failures = readStrings(*f);
      if (const auto e = a.find("error")) attempt.error = e->string();
    }
  if (c.status != CaseStatus::Error) {
    c.failures = readStrings(n.at("failures"));
    if (const auto w = n.find("warnings")) c.warnings = readStrings(*w);
    c.digests = readStringMap(n.at("digests"));
  }
  return c;
}

}  // namespace

nlohmann::json toJson(const CaseResult& c) {
  nlohmann::json j = {{"index", c.index},
                      {"id", c.id},
                      {"key", c.key},
                      {"scene", c.scene},
                      {"scene_file", c.sceneFile},
                      {"technique", c.technique},
                      {"lighting", c.lighting},
                      {"backend", c.backend},
                      {"interpolation", c.interpolation},
                      {"tessellation", c.tessellation},
                      {"width", c.width},
                      {"height", c.height},
                      {"against", c.against},
                      {"surface", c.surface},
                      {"gate", c.gate},
                      {"incremental", c.incremental},
                      {"status", nameOf(kCaseStatusNames, c.status)},
                      {"seconds", c.seconds}};
  if (c.status == CaseStatus::Error) j["error"] = c.error;
  if (c.reference) j["reference"] = toJson(*c.reference);
  if (c.realtime) j["realtime"] = toJson(*c.realtime);
  if (c.external) j["external"] = toJson(*c.external);
  if (c.files) j["files"] = toJson(*c.files);
  if (c.metrics) {
    j["coverage"] = c.coverage;
    j["metrics"] = toJson(*c.metrics);
    j["gates"] = toJson(c.gates);
  }
  if (c.flip) j["flip"] = toJson(*c.flip);
  if (c.histogram) j["histogram"] = toJson(*c.histogram, compare::Mask::Interior);
  if (c.regressions) {
    j["regressions"] = nlohmann::json::array();
    for (const RegressionResult& r : *c.regressions) j["regressions"].push_back(toJson(r));
    j["baseline_status"] = c.baselineStatus;
  }
  for (const CaseResult::BaselineRecord& b : c.baselines) {
    nlohmann::json& record = j["baselines"].emplace_back(
        nlohmann::json{{"file", b.file}, {"driver", b.driver}, {"same_pixels", b.samePixels}, {"pass", b.pass}});
    for (const RegressionResult& r : b.regressions) record["regressions"].push_back(toJson(r));
    if (b.regressions.empty()) record["regressions"] = nlohmann::json::array();
  }
  for (const CaseResult::Attempt& a : c.attempts) {
    nlohmann::json& attempt =
        j["attempts"].emplace_back(nlohmann::json{{"status", nameOf(kCaseStatusNames, a.status)}});
    if (a.status == CaseStatus::Error)
      attempt["error"] = a.error;
    else
      attempt["failures"] = a.failures;
  }
  if (c.status != CaseStatus::Error) {
    j["failures"] = c.failures;
    if (!c.warnings.empty()) j["warnings"] = c.warnings;
    j["digests"] = c.digests;
  }
  return j;
}

nlohmann::json toJson(const SuiteResults& r) {
  nlohmann::json j = headerJson(r);
  for (const CaseResult& c : r.cases) j["cases"].push_back(toJson(c));
  return j;
}

nlohmann::json headerJson(const SuiteResults& r) {
  const Summary& s = r.summary;
  nlohmann::json j = {{"schema", kResultsSchema},
                      {"suite",
                       {{"name", r.suite.name},
                        {"file", r.suite.file},
                        {"hash", r.suite.hash},
                        {"cases", r.suite.cases},
                        {"frames", r.suite.frames},
                        {"scenes", r.suite.scenes},
                        {"case_keys", r.suite.caseKeys},
                        {"mismatch_checks", nlohmann::json::array()}}},
                      {"valo",
                       {{"version", r.valo.version},
                        {"code", r.valo.code},
                        {"reference_code", r.valo.referenceCode},
                        {"platform", r.valo.platform}}},
                      {"shards", nlohmann::json::array()},
                      {"cache", r.cache},
                      {"seconds", r.seconds},
                      {"complete", r.complete},
                      {"baseline", r.baseline ? nlohmann::json{{"file", r.baseline->file},
                                                               {"suite", r.baseline->suite},
                                                               {"regress", r.baseline->regress}}
                                              : nlohmann::json()},
                      {"cases", nlohmann::json::array()},
                      {"summary",
                       {{"cases", s.cases},
                        {"passed", s.passed},
                        {"failed", s.failed},
                        {"errors", s.errors},
                        {"unchanged", s.unchanged},
                        {"warned", s.warned},
                        {"flaky", s.flaky},
                        {"known_failures", s.knownFailures},
                        {"references",
                         {{"rendered", s.references.rendered},
                          {"cache", s.references.cache},
                          {"run", s.references.run},
                          {"cache_discarded", s.references.cacheDiscarded}}}}}};
  for (const Shard& shard : r.shards) j["shards"].push_back({{"index", shard.index}, {"count", shard.count}});
  for (const MismatchCheck& c : r.suite.mismatchChecks) j["suite"]["mismatch_checks"].push_back(toJson(c));
  if (!r.mismatches.empty()) {
    j["mismatches"] = nlohmann::json::array();
    for (const MismatchResult& m : r.mismatches) j["mismatches"].push_back(toJson(m));
    j["summary"]["mismatches"] = s.mismatches;
    j["summary"]["mismatches_failed"] = s.mismatchesFailed;
  }
  return j;
}

void writeResultsFile(const SuiteResults& r, const std::filesystem::path& file) {
  // The header's text around its empty "cases" (keys are sorted: it is there once), the cases
  // written into the gap one by one.
  const std::string header = headerJson(r).dump(1);
  const std::string marker = "\"cases\": []";
  const std::size_t at = header.find(marker);
  scene::writeAtomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << std::string_view(header).substr(0, at) << "\"cases\": [";
    for (std::size_t i = 0; i < r.cases.size(); ++i) out << (i ? ",\n" : "\n") << toJson(r.cases[i]).dump(1);
    out << "\n ]" << std::string_view(header).substr(at + marker.size()) << "\n";
    if (!out.flush()) throw scene::InputError(fmt::format("{}: cannot write", file.string()));
  });
}

SuiteResults readResults(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw scene::InputError(fmt::format("{}: cannot be read", file.string()));
  const auto doc = scene::JsonDocument::load(file);
  const JsonNode root = doc->root();
  if (!root.json().is_object() || root.json().value("schema", "") != kResultsSchema)
    throw scene::InputError(
        fmt::format("{}: not a valo results file (expected schema \"{}\")", file.string(), kResultsSchema));
  SuiteResults r;
  const JsonNode suite = root.at("suite");
  r.suite.name = suite.at("name").string();
  r.suite.file = suite.at("file").string();
  r.suite.hash = suite.at("hash").string();
  r.suite.cases = suite.at("cases").count();
  r.suite.frames = suite.at("frames").integer(1, kMaxInt);
  r.suite.scenes = readStringMap(suite.at("scenes"));
  r.suite.caseKeys = suite.at("case_keys").string();
  if (const auto checks = suite.find("mismatch_checks"))
    for (std::size_t i = 0, n = checks->expectArray(); i < n; ++i)
      r.suite.mismatchChecks.push_back(readMismatchCheck((*checks)[i]));
  if (const auto mismatches = root.find("mismatches"))
    for (std::size_t i = 0, n = mismatches->expectArray(); i < n; ++i)
      r.mismatches.push_back(readMismatchResult((*mismatches)[i]));
  const JsonNode valo = root.at("valo");
  r.valo = {valo.at("version").string(), valo.at("code").string(), valo.at("reference_code").string(), ""};
  if (const auto p = valo.find("platform")) r.valo.platform = p->string();
  const JsonNode shards = root.at("shards");
  for (std::size_t i = 0, n = shards.expectArray(); i < n; ++i) {
    const int count = shards[i].at("count").integer(1, kMaxInt);
    r.shards.push_back({shards[i].at("index").integer(1, count), count});
  }
  r.cache = root.at("cache").string();
  r.seconds = root.at("seconds").number();
  if (const JsonNode b = root.at("baseline"); !b.json().is_null())
    r.baseline = BaselineInfo{b.at("file").string(), b.at("suite").string(), readStrings(b.at("regress"))};
  const JsonNode cases = root.at("cases");
  for (std::size_t i = 0, n = cases.expectArray(); i < n; ++i) r.cases.push_back(readCase(cases[i]));
  const JsonNode s = root.at("summary");
  if (const auto c = root.find("complete")) r.complete = c->boolean();  // earlier files were always complete
  r.summary.cases = s.at("cases").count();
  r.summary.passed = s.at("passed").count();
  r.summary.failed = s.at("failed").count();
  r.summary.errors = s.at("errors").count();
  r.summary.unchanged = s.at("unchanged").count();
  if (const auto w = s.find("warned")) r.summary.warned = w->count();
  if (const auto f = s.find("flaky")) r.summary.flaky = f->count();
  if (const auto k = s.find("known_failures")) r.summary.knownFailures = k->count();
  if (const auto m = s.find("mismatches")) r.summary.mismatches = m->count();
  if (const auto m = s.find("mismatches_failed")) r.summary.mismatchesFailed = m->count();
  const JsonNode refs = s.at("references");
  r.summary.references = {refs.at("rendered").count(), refs.at("cache").count(), refs.at("run").count(),
                          refs.at("cache_discarded").count()};
  return r;
}

}  // namespace valo::suite
