#pragma once
// Mismatch tests (docs/gating.md, "Mismatch tests"), as Mozilla's `!=` reftests: two realtime
// frames of a suite that differ in one part of the matrix (a technique, a lighting model, a
// backend ...) must differ in their images by at least what a gate says, proving that the toggle
// changes what is drawn. A scene entry's "must_differ" asks for them; they are judged from the
// frames' EXRs in the output folder, by valo suite when it rendered both frames and by valo merge.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/gate.hpp"
#include "scene/json_reader.hpp"

namespace valo::suite {

// One pair of frames: `b` is judged against `a` (its reference in every metric).
struct MismatchCheck {
  std::string id;    // "A.differs-in-PART-VALUE"
  std::string a, b;  // realtime frame ids (SuiteCase::realtimeId)
  std::string gate;  // must pass: e.g. interior.rmse>1e-3
};

enum class MismatchStatus : std::uint8_t { Pass, Fail, Error };

struct MismatchResult {
  MismatchCheck check;
  MismatchStatus status = MismatchStatus::Error;
  std::vector<compare::GateResult> gates;
  std::string error;  // status Error: a frame could not be read (its cases could not run)
};

// The checks whose two frames are both in `frames` (those a run rendered), each judged from
// OUTPUT/realtime/ID.exr.
std::vector<MismatchResult> checkMismatches(const std::vector<MismatchCheck>& checks,
                                            const std::filesystem::path& output, const std::set<std::string>& frames);

nlohmann::json toJson(const MismatchCheck& check);
MismatchCheck readMismatchCheck(const scene::JsonNode& node);
nlohmann::json toJson(const MismatchResult& result);
MismatchResult readMismatchResult(const scene::JsonNode& node);

}  // namespace valo::suite
