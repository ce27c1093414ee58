#pragma once
// FLIP, the perceptual difference evaluator for alternating images: LDR-FLIP (Andersson, Nilsson,
// Akenine-Möller, Oskarsson, Åström, Fairchild, "FLIP: A Difference Evaluator for Alternating
// Images", HPG 2020) and HDR-FLIP (Andersson, Nilsson, Shirley, Akenine-Möller, "Visualizing
// Errors in Rendered High Dynamic Range Images", Eurographics 2021), written from the papers.
//
// HDR-FLIP evaluates LDR-FLIP on tone-mapped exposures of both images and keeps each pixel's
// largest error. Its automatic exposure range comes from luminance statistics of the reference;
// taken over every pixel, an image that is mostly black background has a median of 0 and the
// range collapses (the widely used implementation then reports an error of 0 for any test
// image). valo takes the statistics from the reference's covered pixels (A > 0) and, failing
// that, from its pixels of non-zero luminance, and reports which it used (docs/compare.md).

#include <cmath>
#include <optional>
#include <string>

#include "compare/image_pair.hpp"
#include "scene/big_array.hpp"
#include "scene/enum_names.hpp"

namespace valo::compare {

enum class FlipMode { Auto, Ldr, Hdr };  // Auto: LDR-FLIP when both inputs are display images
inline constexpr scene::EnumNames<FlipMode, 3> kFlipModeNames{
    {{FlipMode::Auto, "auto"}, {FlipMode::Ldr, "ldr"}, {FlipMode::Hdr, "hdr"}}};

struct FlipOptions {
  // Pixels per degree of visual angle: a 0.7 m wide, 3840-pixel display seen from 0.7 m, FLIP's
  // standard observer (≈ 67.02).
  double pixelsPerDegree = 0.7 * (3840.0 / 0.7) * (M_PI / 180.0);
  FlipMode mode = FlipMode::Auto;
  // HDR-FLIP exposure range in stops (START:STOP); unset: automatic.
  std::optional<std::pair<double, double>> exposures;
  int exposureCount = 0;  // 0: max(2, ceil(stop − start)), as the HDR-FLIP paper
};

// How FLIP was computed: the "flip" object of a comparison's JSON (compare.hpp).
struct FlipSettings {
  bool hdr = false;
  double pixelsPerDegree = 0;
  double startExposure = 0, stopExposure = 0;  // HDR only
  int exposureCount = 0;                       // HDR only
  std::string exposureSource;                  // HDR only: "explicit", "covered pixels", ...
};

struct FlipResult : FlipSettings {
  scene::BigArray<float> error;  // per pixel, in [0, 1], row-major
};

FlipResult flip(const ImagePair& pair, const FlipOptions& options);

}  // namespace valo::compare
