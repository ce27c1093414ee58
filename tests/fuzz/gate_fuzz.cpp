// libFuzzer target: gate expressions (compare/gate.hpp), parsed and evaluated against a metrics
// set that holds numbers, NaN, Inf and values that were not computed.
#include <cmath>
#include <cstdint>
#include <string>

#include "compare/gate.hpp"
#include "scene/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace valo::compare;
  static const Metrics metrics = [] {
    Metrics m;
    MaskMetrics& all = m[int(Mask::All)];
    all.pixels = 10, all.ssim.mean = 0.99, all.flip = FlipStats{0.01, 0.2};
    all.channels[kPooled].mae = 0.1, all.channels[kPooled].rmse = 0.2, all.channels[kPooled].max = 1;
    all.channels[kPooled].over = {{0.01, 3, 0.3}};
    MaskMetrics& interior = m[int(Mask::Interior)];
    interior.pixels = 5, interior.nonfinitePixels = 1, interior.ssim.mean = std::nan("");
    interior.channels[kPooled].rmse = std::nan(""), interior.channels[kPooled].max = INFINITY;
    return m;
  }();
  try {
    const auto terms = parseGate(std::string(reinterpret_cast<const char*>(data), size));
    evaluateGate(terms, metrics);
    overThresholds(terms);
  } catch (const valo::scene::InputError&) {
  }
  return 0;
}
