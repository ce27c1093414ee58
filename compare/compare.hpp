#pragma once
// Comparing a test image against a reference: every metric over every mask, as a value and as
// the versioned JSON (schema "valo.compare/1", docs/compare.md) that gates and reports read.

#include <array>
#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/error_stats.hpp"
#include "compare/flip.hpp"
#include "compare/gate.hpp"
#include "compare/image_pair.hpp"
#include "compare/ssim.hpp"

namespace valo::compare {

inline constexpr const char* kCompareSchema = "valo.compare/1";

struct CompareOptions {
  std::vector<double> thresholds = {0.01};  // over(T) thresholds (the gate's are added)
  bool ssim = true;                         // SSIM on luminance
  bool flip = true;                         // LDR- or HDR-FLIP
  FlipOptions flipOptions;
};

struct FlipStats {
  double mean = 0, max = 0;  // NaN when a pixel of the mask holds NaN or Inf
  int maxX = -1, maxY = -1;
};

struct Comparison {
  int width = 0, height = 0;
  std::array<std::size_t, 4> pixels{};           // per Mask
  std::array<std::size_t, 4> nonfinitePixels{};  // per Mask: a NaN or Inf in either image
  MaskedStats stats;
  std::array<SsimMean, 4> ssim{};
  bool hasFlip = false;
  FlipResult flip;
  std::array<FlipStats, 4> flipStats{};
};

Comparison compareImages(const ImagePair& pair, const CompareOptions& options);

// {"schema", "inputs", "coverage", "masks", "flip", "metrics"}; `metrics` is what gates read.
nlohmann::json toJson(const Comparison& comparison, const ComparedImage& reference, const ComparedImage& test,
                      const ImagePair& pair);

}  // namespace valo::compare
