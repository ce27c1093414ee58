// The visibility contract (scene/visibility.hpp) on scenes that see the inside of closed objects
// or cut them by the clipping planes: under each cull mode, with and without two-sided lighting,
// the software rasterizer agrees with the ray-cast of its technique (values within the
// realtime bounds, coverage and object id but at snapping-explained pixels), and the exact
// reference sees what its finely tessellated ray-cast sees.
#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "tests/realtime/raycast_agreement.hpp"
#include "tests/realtime/visibility_agreement.hpp"
#include "tests/realtime/visibility_scenes.hpp"

namespace valo::realtime {
namespace {

class Visibility : public ::testing::TestWithParam<std::tuple<scene::CullMode, bool>> {};

TEST_P(Visibility, SoftAgreesWithTheRayCastOfItsTechnique) {
  const auto [cull, twoSided] = GetParam();
  for (const test::VisibilityScene& v : test::visibilityScenes(cull, twoSided))
    for (const Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      const std::string what = v.name + " " + shadingName(shading);
      RasterOptions options;
      options.shading = shading;
      options.aov = true;
      const scene::Image soft = rasterize(v.scene, options).image;
      // Values to the realtime bounds where the default culling leaves enough to compare (front
      // culling shows little of these scenes).
      if (cull == scene::CullMode::Back) expectMatchesRayCast(v.scene, shading, soft, what);
      reference::ReferenceOptions ray;
      ray.surface = surfaceOf(shading), ray.aov = true;
      EXPECT_EQ(test::unexplainedIdDifferences(reference::renderReference(v.scene, ray).image, soft, what), 0u) << what;
    }
}

TEST_P(Visibility, ExactSeesWhatItsFineTessellationSees) {
  const auto [cull, twoSided] = GetParam();
  for (const test::VisibilityScene& v : test::visibilityScenes(cull, twoSided)) {
    reference::ReferenceOptions options;
    options.aov = true;
    const scene::Image exact = reference::renderReference(v.scene, options).image;
    options.surface = reference::Surface::Phong, options.segments = 512;
    const scene::Image fine = reference::renderReference(v.scene, options).image;
    EXPECT_EQ(test::unexplainedIdDifferences(exact, fine, v.name), 0u) << v.name;
  }
}

// The held-out scene by the numbers: culling back faces, the inside of the opened sphere is not
// visible and every pixel inside its outline sees the wall; without culling, the sphere's inside.
TEST(Visibility, OpenedSphereShowsTheWallOnlyWhenBackFacesAreCulled) {
  for (const scene::CullMode cull : {scene::CullMode::Back, scene::CullMode::None}) {
    const scene::Scene s = test::visibilityScenes(cull, false)[0].scene;
    reference::ReferenceOptions options;
    options.aov = true;
    const scene::Image exact = reference::renderReference(s, options).image;
    const int centreId = int(exact.at(80, 60, exact.channel("id")));
    EXPECT_EQ(centreId, cull == scene::CullMode::Back ? 1 : 0) << scene::cullModeName(cull);
    RasterOptions raster;
    raster.shading = Shading::Phong, raster.aov = true;
    const scene::Image soft = rasterize(s, raster).image;
    EXPECT_EQ(int(soft.at(80, 60, soft.channel("id"))), centreId) << scene::cullModeName(cull);
  }
}

INSTANTIATE_TEST_SUITE_P(CullModes, Visibility,
                         ::testing::Combine(::testing::Values(scene::CullMode::Back, scene::CullMode::Front,
                                                              scene::CullMode::None),
                                            ::testing::Bool()),
                         [](const auto& p) {
                           return std::string(scene::cullModeName(std::get<0>(p.param))) +
                                  (std::get<1>(p.param) ? "_TwoSided" : "_OneSided");
                         });

}  // namespace
}  // namespace valo::realtime
