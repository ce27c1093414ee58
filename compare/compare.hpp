#pragma once
// Comparing a test image against a reference: every metric over every mask (metrics.hpp), and
// the versioned JSON (schema "valo.compare/1", docs/compare.md) that gates and reports read.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/flip.hpp"
#include "compare/gate.hpp"
#include "compare/image_pair.hpp"
#include "compare/metrics.hpp"

namespace valo::compare {

inline constexpr const char* kCompareSchema = "valo.compare/1";

struct ShiftRequest {
  int radius = 0;
  double threshold = 0;
  friend bool operator==(const ShiftRequest&, const ShiftRequest&) = default;
};

struct CompareOptions {
  std::vector<double> thresholds = {0.01};  // over(T) thresholds (the gate's are added)
  std::vector<LocalRequest> local;          // local(N) windows, computed only where asked
  std::vector<ShiftRequest> shifts;         // shift(R,T) tolerances, for every mask
  std::vector<double> biasAlphas;           // bias(α) tests: run by the caller, which has the frames (bias_test.hpp)
  bool ssim = true;                         // SSIM on luminance
  bool flip = true;                         // LDR- or HDR-FLIP
  FlipOptions flipOptions;
};

// Adds to `options` what the terms read that is computed on request: over(T) thresholds, local(N)
// windows and shift(R,T) tolerances.
void requestFor(const std::vector<GateTerm>& terms, CompareOptions& options);

struct Comparison {
  int width = 0, height = 0;
  Metrics metrics;
  std::optional<FlipResult> flip;  // when FLIP was computed (options.flip)

  const ErrorStats& stats(Mask mask, int channel = kPooled) const { return metrics[int(mask)].channels[channel]; }
};

Comparison compareImages(const ImagePair& pair, const CompareOptions& options);

// What a comparison's JSON says of its inputs: how the masks were found, and warnings (a
// display image compared with a linear one).
std::string coverageNote(const ImagePair& pair);
std::vector<std::string> warnings(const ComparedImage& reference, const ComparedImage& test);

// {"schema", "inputs", "coverage", "warnings", "flip", "metrics", "gates", "pass"}.
nlohmann::json toJson(const Comparison& comparison, const ComparedImage& reference, const ComparedImage& test,
                      const ImagePair& pair, const std::vector<GateResult>& gates);

}  // namespace valo::compare
