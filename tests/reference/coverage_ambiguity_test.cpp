// reference/coverage_ambiguity.hpp against the closed form: a sphere centred on the view axis
// projects to a circle whose radius in pixels is tan(asin(R / D)) / tan(fov / 2) · H / 2, so a
// pixel centre's distance to the coverage edge is its distance to that circle.
#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "reference/coverage_ambiguity.hpp"

namespace valo::reference {
namespace {

TEST(CoverageAmbiguity, FlagsThePixelCentresWithinDeltaOfTheExactSilhouette) {
  scene::Scene s;
  s.camera.position = {0, 0, 4};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fovYDeg = 36;
  s.camera.width = 96, s.camera.height = 72;
  s.lights = {scene::DirectionalLight{glm::normalize(glm::dvec3(-1, -1, -2)), {1, 1, 1}}};
  scene::Object o;
  o.name = "sphere";
  o.shape = scene::Sphere{{0, 0, 0}, 1};
  o.material = {{0.1, 0.1, 0.1}, {0.7, 0.2, 0.1}, {0.5, 0.5, 0.5}, 20};
  o.tessellation = scene::defaultTessellation(o.shape);
  s.objects = {o};
  ReferenceOptions options;
  options.surface = Surface::Exact;
  const Reference ref(s, options);

  const int w = s.camera.width, h = s.camera.height;
  const double radius = std::tan(std::asin(1.0 / 4.0)) / std::tan(18.0 * std::numbers::pi / 180.0) * (h / 2.0);
  const double delta = 0.1;
  const std::vector<std::uint8_t> all(std::size_t(w) * h, 1);
  const std::vector<std::uint8_t> ambiguous = ambiguousCoverage(ref, w, h, all, delta);
  int flagged = 0, near = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double edge = std::fabs(std::hypot(x + 0.5 - w / 2.0, y + 0.5 - h / 2.0) - radius);
      const bool a = ambiguous[std::size_t(y) * w + x] != 0;
      flagged += a;
      if (edge < 0.9 * delta) {
        ++near;
        EXPECT_TRUE(a) << "pixel (" << x << ", " << y << ") is " << edge << " px from the edge";
      }
      if (edge > 1.001 * delta) {
        EXPECT_FALSE(a) << "pixel (" << x << ", " << y << ") is " << edge << " px from the edge";
      }
    }
  EXPECT_GT(near, 10) << "the test needs pixels near the edge: " << radius << " px radius";
  EXPECT_GE(flagged, near);
  // Only candidates are probed.
  const std::vector<std::uint8_t> none(std::size_t(w) * h, 0);
  const auto nothing = ambiguousCoverage(ref, w, h, none, delta);
  EXPECT_EQ(std::count(nothing.begin(), nothing.end(), 1), 0);
  EXPECT_THROW(ambiguousCoverage(ref, w, h, std::vector<std::uint8_t>(3), delta), std::invalid_argument);
}

}  // namespace
}  // namespace valo::reference
