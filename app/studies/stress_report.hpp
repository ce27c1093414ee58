#pragma once
// What `valo stress` measured (docs/stress.md): one record per case, written once as stress.json
// (schema "valo.stress/1") and once as stress.md. Errors are |difference| relative to
// max(1, |reference|); a non-finite error is written as "nan" or "inf".
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/studies/stress_catalogue.hpp"

namespace valo::studies {

// One technique on one backend against the ray-cast of its technique
// (reference::measureAgreement). `error` is set, and the numbers are not, when it could not render.
struct StressFrame {
  std::string technique, backend;
  std::optional<std::string> error;
  std::size_t nonFinite = 0;
  double maxError = 0, meanError = 0;
  int maxX = 0, maxY = 0;
  std::size_t interior = 0, overBound = 0, atEdges = 0, coverageDiffers = 0, unexplainedCoverage = 0;
  std::optional<std::size_t> visibilityDiffers;  // the visibility cases: pixels seeing other objects
};

// The lighting equation in float at each of the exact reference's hits: in render space (how
// valo's rasterizers evaluate) and in world space (what evaluating there would give).
struct FloatEvaluation {
  std::size_t samples = 0, nonFinite = 0, overBound = 0;
  double maxError = 0, worldSpaceMaxError = 0;
};

struct StressCaseReport {
  std::string name, category, description;
  StressBounds bounds;                // as applied: specularGate has added maxSpecular
  std::optional<double> maxSpecular;  // the specular-gate cases
  // The visibility cases: the exact reference's ray-cast tessellation, and the pixels off any
  // boundary where the two see different objects.
  std::optional<std::pair<int, std::size_t>> visibility;
  FloatEvaluation floatEvaluation;
  std::optional<double> minNdotL, minNdotV;  // the smallest positive values met
  std::vector<StressFrame> realtime;
  std::size_t triangles = 0, referenceNonFinite = 0;
  std::string invariantTo;  // "" unless the case must render as another
  // "exact", then "soft.<technique>": the largest difference from the same frame of invariantTo.
  std::vector<std::pair<std::string, double>> invariance;
  double peakMiB = 0, seconds = 0;
  std::vector<std::string> failures;

  bool passed() const { return failures.empty(); }
  double worstInvariance() const;
};

struct StressReport {
  std::vector<std::string> backends;
  std::vector<StressCaseReport> cases;

  int casesPassed() const;
  bool passed() const { return casesPassed() == int(cases.size()); }
};

nlohmann::json toJson(const StressReport& report);
std::string markdown(const StressReport& report);

}  // namespace valo::studies
