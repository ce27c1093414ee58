// libFuzzer target: an image pair made of the input's bytes taken as raw floats (so NaN, ±Inf,
// subnormals and values near float's limits in colour and in coverage all occur), compared with
// every metric, HDR-FLIP included, and gated. Besides not crashing, what must hold is checked:
// a mask holding a non-finite pixel fails every gate on it, FLIP is in [0, 1] wherever both
// images are finite (overflow in the tone curve once made it NaN and the mean ~0), shift(R,T)
// counts a fraction of its mask and local(N) is never negative.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "compare/compare.hpp"
#include "compare/gate.hpp"
#include "scene/error.hpp"
#include "tests/compare/metrics_json.hpp"

namespace {

valo::compare::ComparedImage imageFrom(const std::uint8_t*& data, std::size_t& size, int w, int h, const char* label) {
  valo::scene::Image image(w, h);  // RGBA
  for (float& v : image.pixels()) {
    std::uint32_t bits = 0;
    const std::size_t n = std::min<std::size_t>(4, size);
    std::memcpy(&bits, data, n);
    data += n, size -= n;
    std::memcpy(&v, &bits, sizeof v);
  }
  return {std::move(image), valo::compare::Encoding::Linear, label};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const int w = 1 + data[0] % 24, h = 1 + data[1] % 24;
  data += 2, size -= 2;
  const auto ref = imageFrom(data, size, w, h, "ref");
  const auto test = imageFrom(data, size, w, h, "test");
  try {
    const valo::compare::ImagePair pair(ref, test);
    valo::compare::CompareOptions options;
    options.local = {{valo::compare::Mask::All, valo::compare::kPooled, 3}};
    options.shifts = {{1, 0.01}};
    const valo::compare::Comparison c = valo::compare::compareImages(pair, options);
    // The tolerance models: a fraction of the mask, a window's mean error that is never negative.
    for (const valo::compare::MaskMetrics& m : c.metrics)
      for (const valo::compare::ShiftCount& s : m.shift)
        if (!(s.fraction >= 0 && s.fraction <= 1) || s.pixels > m.pixels) std::abort();
    if (!(c.metrics[int(valo::compare::Mask::All)].channels[valo::compare::kPooled].local.at(0).mean >= 0))
      std::abort();
    for (std::size_t p = 0; p < pair.pixels(); ++p) {
      bool finite = true;
      for (int i = 0; i < 2; ++i)
        for (int ch = 0; ch < 3; ++ch)
          finite = finite && std::isfinite(pair.plane(i == 1, valo::compare::Channel(ch))[p]);
      const float e = c.flip->error[p];
      if (finite && !(e >= 0.0f && e <= 1.0f)) std::abort();  // FLIP outside [0, 1] on finite input
    }
    // The gate reads the metrics as a results file holds them.
    const valo::compare::Metrics metrics = valo::compare::throughJson(c.metrics);
    for (valo::compare::Mask mask : valo::compare::kMasks) {
      if (metrics[int(mask)].nonfinitePixels == 0) continue;
      const auto results =
          valo::compare::evaluateGate(valo::compare::parseGate(std::string(maskName(mask)) + ".max<1e38"), metrics);
      if (results[0].pass) std::abort();  // a non-finite pixel passed a gate
    }
  } catch (const valo::scene::InputError&) {
  }
  return 0;
}
