#include "valo/valo.hpp"

#include <fmt/format.h>

#include "compare/gate.hpp"
#include "compare/image_pair.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"

namespace valo {

scene::Scene loadScene(const std::filesystem::path& file) { return scene::loadScene(file); }

scene::Image renderReference(const scene::Scene& scene, const ReferenceOptions& options) {
  return reference::renderReference(scene, options).image;
}

scene::Image rasterize(const scene::Scene& scene, const RasterOptions& options) {
  return app::makeRenderer(scene, options, scene::nameOf(app::kBackendNames, options.backend))({}).image;
}

scene::Image readImage(const std::filesystem::path& file) { return scene::readImage(file).image; }

void writeImage(const std::filesystem::path& file, const scene::Image& image) {
  const std::string extension = file.extension().string();
  if (extension == ".exr")
    scene::writeExr(image, file);
  else if (extension == ".png")
    scene::writePng(image, file);
  else
    throw InputError(fmt::format("{}: valo writes .exr and .png images, not '{}'", file.string(), extension));
}

CompareResult compareImages(const scene::Image& reference, const scene::Image& test, const CompareOptions& options) {
  const compare::ComparedImage a{reference, compare::Encoding::Linear, "reference"},
      b{test, compare::Encoding::Linear, "test"};
  return compare::compareImages(compare::ImagePair(a, b), options);
}

GateResult evaluateGate(const CompareResult& result, std::string_view expression) {
  GateResult out;
  out.passed = true;
  for (const compare::GateResult& r : compare::evaluateGate(compare::parseGate(expression), result.metrics)) {
    if (r.pass) continue;
    out.passed = false;
    out.failures.push_back(fmt::format("{}: {}", r.term, r.reason));  // the reason holds the value
  }
  return out;
}

}  // namespace valo
