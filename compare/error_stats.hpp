#pragma once
// Error statistics of |Δ| = |test − ref| per mask and channel (docs/compare.md, "Metrics").
// Δ is formed in float, as OpenImageIO's compare does, and summed in double (the relMSE and
// SMAPE terms are divided in float).

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

#include "compare/image_pair.hpp"
#include "compare/local_error.hpp"

namespace valo::compare {

// The channels statistics are kept for: R, G, B, luminance Y, and R, G, B pooled ("rgb": their
// values together, as OpenImageIO's compare pools all channels).
inline constexpr int kStatChannels = 5;
inline constexpr int kPooled = 4;
inline const char* statChannelName(int channel) { return channel == kPooled ? "rgb" : channelName(Channel(channel)); }

// Nearest-rank percentiles of |Δ|: the smallest value with at least p % of the finite values
// at or below it (sorted[ceil(p/100 · n) − 1]).
inline constexpr std::array<double, 4> kPercentiles = {50.0, 95.0, 99.0, 99.9};

struct OverCount {
  double threshold = 0;
  std::size_t pixels = 0;  // pixels with |Δ| > threshold (pooled: in any of R, G, B); non-finite count as over
  double fraction = 0;     // of the mask's pixels
};

struct ErrorStats {
  std::size_t pixels = 0;           // pixels of the mask
  std::size_t nonfinitePixels = 0;  // pixels with NaN or ±Inf in a compared channel of either image
  std::size_t values = 0;           // pixel values compared (pixels, or 3 × pixels pooled)
  std::size_t nonfinite = 0;        // values where either image holds NaN or ±Inf: left out of every sum
  double mae = 0, mse = 0, rmse = 0;
  double max = 0;            // +inf when any value is non-finite
  int maxX = -1, maxY = -1;  // first pixel (row-major) holding the max
  int maxChannel = -1;       // 0..2 for R, G, B (pooled) or the channel itself
  float maxRef = 0, maxTest = 0;
  double peak = 1;  // PSNR peak: 1, or the largest |value| of either image when above 1 (HDR)
  double psnr = std::numeric_limits<double>::infinity();
  double relmse = 0;  // mean Δ² / (ref² + 0.01) (Rousselle et al. 2011)
  double smape = 0;   // mean 2|Δ| / (|ref| + |test|), 0 where both are 0
  std::array<float, kPercentiles.size()> percentiles{};
  std::vector<OverCount> over;
  std::vector<LocalError> local;  // the local(N) windows a gate asked for (compare.hpp)
};

// Statistics for each mask of kMasks (indexed by the Mask value) and each stat channel.
using MaskedStats = std::array<std::array<ErrorStats, kStatChannels>, 4>;
MaskedStats errorStats(const ImagePair& pair, const std::vector<double>& thresholds);

}  // namespace valo::compare
