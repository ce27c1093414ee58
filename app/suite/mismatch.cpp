#include "app/suite/mismatch.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "compare/compare.hpp"
#include "scene/enum_names.hpp"

namespace valo::suite {
namespace {

constexpr scene::EnumNames<MismatchStatus, 3> kMismatchStatusNames{
    {{MismatchStatus::Pass, "pass"}, {MismatchStatus::Fail, "fail"}, {MismatchStatus::Error, "error"}}};

MismatchResult judge(const MismatchCheck& check, const std::filesystem::path& output) {
  MismatchResult r{check, MismatchStatus::Error, {}, ""};
  try {
    const auto frame = [&](const std::string& id) { return output / "realtime" / (id + ".exr"); };
    for (const std::string& id : {check.a, check.b})
      if (!std::filesystem::exists(frame(id))) throw std::runtime_error(fmt::format("frame {} was not rendered", id));
    const auto [a, b] = compare::loadComparedImages(frame(check.a), frame(check.b));
    const compare::ImagePair pair(a, b);
    const std::vector<compare::GateTerm> terms = compare::parseGate(check.gate);
    compare::CompareOptions options;
    compare::requestFor(terms, options);
    r.gates = compare::evaluateGate(terms, compare::compareImages(pair, options).metrics);
    r.status = std::all_of(r.gates.begin(), r.gates.end(), [](const compare::GateResult& g) { return g.pass; })
                   ? MismatchStatus::Pass
                   : MismatchStatus::Fail;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

}  // namespace

std::vector<MismatchResult> checkMismatches(const std::vector<MismatchCheck>& checks,
                                            const std::filesystem::path& output, const std::set<std::string>& frames) {
  std::vector<MismatchResult> out;
  for (const MismatchCheck& c : checks)
    if (frames.count(c.a) && frames.count(c.b)) out.push_back(judge(c, output));
  return out;
}

nlohmann::json toJson(const MismatchCheck& c) { return {{"id", c.id}, {"a", c.a}, {"b", c.b}, {"gate", c.gate}}; }

MismatchCheck readMismatchCheck(const scene::JsonNode& n) {
  return {n.at("id").string(), n.at("a").string(), n.at("b").string(), n.at("gate").string()};
}

nlohmann::json toJson(const MismatchResult& r) {
  nlohmann::json j = toJson(r.check);
  j["status"] = scene::nameOf(kMismatchStatusNames, r.status);
  j["gates"] = compare::toJson(r.gates);
  if (r.status == MismatchStatus::Error) j["error"] = r.error;
  return j;
}

MismatchResult readMismatchResult(const scene::JsonNode& n) {
  MismatchResult r;
  r.check = readMismatchCheck(n);
  r.status = n.at("status").choice(kMismatchStatusNames);
  r.gates = compare::readGateResults(n.at("gates"));
  if (r.status == MismatchStatus::Error) r.error = n.at("error").string();
  return r;
}

}  // namespace valo::suite
