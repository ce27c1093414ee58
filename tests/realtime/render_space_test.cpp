// Render space (docs/conventions.md): a scene moved far from the world's origin renders as it does
// at the origin, from the reference and from the software rasterizer. Without camera-relative
// evaluation, float vertices 1e7 from the origin are rounded to 0.5 and V = eye - P cancels.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

// The thesis sphere with a point light added, so that positions enter the lighting too.
scene::Scene sphereScene() {
  scene::Scene s = scene::loadScene(fs::path(VALO_DATA_DIR) / "scenes" / "thesis-sphere.json",
                                    scene::DataPath(std::vector<fs::path>{}));
  s.lights.push_back(scene::PointLight{{1.5, 2, 3}, {0.5, 0.5, 0.5}, {1, 0, 0.05}});
  s.camera.width = 160, s.camera.height = 120;
  return s;
}

// Everything moved by `offset`: the camera, the lights and either each object's transform or, with
// `viaCenter`, the sphere's own centre.
scene::Scene translated(scene::Scene s, const glm::dvec3& offset, bool viaCenter) {
  s.camera.position += offset;
  s.camera.target += offset;
  for (scene::Light& light : s.lights)
    if (auto* p = std::get_if<scene::PointLight>(&light)) p->position += offset;
  for (scene::Object& o : s.objects) {
    if (viaCenter)
      std::get<scene::Sphere>(o.shape).center += offset;
    else
      o.transform.translate += offset;
  }
  return s;
}

// The largest |difference| over every channel and pixel (coverage included).
double maxDifference(const scene::Image& a, const scene::Image& b) {
  double worst = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 4; ++c) {
        const double d = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c)));
        worst = std::max(worst, std::isnan(d) ? INFINITY : d);
      }
  return worst;
}

class FarFromTheOrigin : public ::testing::TestWithParam<double> {};

TEST_P(FarFromTheOrigin, RendersAsAtTheOrigin) {
  const scene::Scene base = sphereScene();
  // Not a power of two on any axis, so that eye and object do not cancel exactly.
  const glm::dvec3 offset = GetParam() * glm::dvec3(0.7316829, -0.4182736, 0.5381904);
  for (const bool viaCenter : {false, true}) {
    const scene::Scene far = translated(base, offset, viaCenter);
    const std::string what = fmt::format("offset {:g}{}", GetParam(), viaCenter ? " (sphere centre)" : " (transform)");
    for (const reference::Surface surface :
         {reference::Surface::Exact, reference::Surface::Phong, reference::Surface::Gouraud}) {
      const double d = maxDifference(reference::renderReference(base, {surface}).image,
                                     reference::renderReference(far, {surface}).image);
      EXPECT_LE(d, 1e-6) << what << ": reference, surface " << reference::surfaceName(surface);
    }
    for (const Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      RasterOptions o;
      o.shading = shading;
      const double d = maxDifference(rasterize(base, o).image, rasterize(far, o).image);
      EXPECT_LE(d, 1e-5) << what << ": software rasterizer, " << shadingName(shading);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Offsets, FarFromTheOrigin, ::testing::Values(1e4, 1e6, 1e7),
                         [](const auto& p) { return fmt::format("at_1e{}", int(std::log10(p.param))); });

}  // namespace
}  // namespace valo::realtime
