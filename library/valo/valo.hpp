#pragma once
// valo's library facade (docs/library.md): load a scene, render its exact reference and its
// realtime frames, read and write images, compare them and judge the comparison by a gate, in
// the terms the command line uses. Every name here is stable; it aliases the modules' own types,
// so a caller who needs more (AOVs, stats, FLIP settings) reaches them through the same objects.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "app/realtime_backend.hpp"
#include "compare/compare.hpp"
#include "realtime/raster_options.hpp"
#include "reference/reference.hpp"
#include "scene/error.hpp"
#include "scene/image.hpp"
#include "scene/scene.hpp"

namespace valo {

// Bad input: the one-line message `valo` prints before exiting with 2.
using InputError = scene::InputError;

using Shading = realtime::Shading;
using Backend = app::Backend;
using ReferenceOptions = reference::ReferenceOptions;
using CompareOptions = compare::CompareOptions;
using CompareResult = compare::Comparison;

struct RasterOptions : realtime::RasterOptions {
  Backend backend = Backend::Soft;
};

// A scene file (docs/scene-format.md); meshes named by relative path are found beside it, then
// on VALO_DATA_PATH, then on the built-in data path.
scene::Scene loadScene(const std::filesystem::path& file);

// The exact reference (docs/reference.md): the lighting equations in double at every pixel centre.
scene::Image renderReference(const scene::Scene& scene, const ReferenceOptions& options = {});

// One realtime frame. Throws InputError when `options.backend` was not built into this valo.
scene::Image rasterize(const scene::Scene& scene, const RasterOptions& options = {});

// Any image OpenImageIO reads; float files are linear, 8- and 16-bit ones keep their encoded
// values. Images are written as EXR (.exr) or PNG (.png, linear values clamped and quantized).
scene::Image readImage(const std::filesystem::path& file);
void writeImage(const std::filesystem::path& file, const scene::Image& image);

// Every metric of `test` against `reference`, both taken as linear (docs/compare.md).
CompareResult compareImages(const scene::Image& reference, const scene::Image& test,
                            const CompareOptions& options = {});

struct GateResult {
  bool passed = false;
  // Each failing term with its value, e.g. "interior.max<2e-4: 0.031 is not < 0.0002".
  std::vector<std::string> failures;
};

// A gate expression ("interior.max<2e-4,flip.mean<0.01", docs/compare.md "Gates") over a
// comparison. Throws InputError naming the term that does not parse. A term whose value the
// comparison lacks (an over(T) threshold not in options.thresholds, FLIP when it was off) fails.
GateResult evaluateGate(const CompareResult& result, std::string_view expression);

}  // namespace valo
