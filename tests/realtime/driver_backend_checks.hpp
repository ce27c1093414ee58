#pragma once
// What every backend that drives a real pipeline (GL, Vulkan) must do, checked the same way for
// each: the visibility contract against the ray-cast, and every technique and interpolation drawn
// with valo's image layout (row 0 at the top, the AOV channels).
#include <filesystem>
#include <functional>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/raycast_agreement.hpp"
#include "tests/realtime/visibility_agreement.hpp"
#include "tests/realtime/visibility_scenes.hpp"

namespace valo::realtime::test {

// One frame of the backend under test.
using DrawFrame = std::function<RasterResult(const scene::Scene&, const RasterOptions&)>;

// The visibility contract (scene/visibility.hpp) through the pipeline's culling and
// gl_FrontFacing: the same objects as the ray-cast of each technique under every cull mode,
// two-sided or not, and the realtime bounds on values under the default culling.
inline void expectVisibilityContract(const DrawFrame& draw) {
  for (const scene::CullMode cull : {scene::CullMode::Back, scene::CullMode::Front, scene::CullMode::None})
    for (const bool twoSided : {false, true})
      for (const valo::test::VisibilityScene& v : valo::test::visibilityScenes(cull, twoSided))
        for (const Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
          const std::string what = fmt::format("{} {} cull {}{}", v.name, shadingName(shading),
                                               scene::cullModeName(cull), twoSided ? " two-sided" : "");
          RasterOptions options;
          options.shading = shading;
          options.aov = true;
          const scene::Image image = draw(v.scene, options).image;
          if (cull == scene::CullMode::Back) expectMatchesRayCast(v.scene, shading, image, what, 2.0 / 256, true);
          reference::ReferenceOptions ray;
          ray.surface = surfaceOf(shading), ray.aov = true;
          EXPECT_EQ(valo::test::unexplainedIdDifferences(reference::renderReference(v.scene, ray).image, image, what),
                    0u)
              << what;
        }
}

// check(scene, options, what) for multi-object.json under every technique and interpolation, at
// 160x90 with AOVs; `what` names the technique and interpolation.
template <typename Check>
void forEveryTechniqueAndInterpolation(const Check& check) {
  const scene::Scene s =
      scene::loadScene(std::filesystem::path(VALO_DATA_DIR) / "scenes" / "multi-object.json", scene::DataPath());
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Unlit, Shading::Wireframe})
    for (Interpolation interpolation : {Interpolation::Perspective, Interpolation::Screen}) {
      RasterOptions options;
      options.shading = shading;
      options.interpolation = interpolation;
      options.aov = true;
      options.width = 160, options.height = 90;
      check(s, options, fmt::format("{} {}", shadingName(shading), interpolationName(interpolation)));
    }
}

// Every technique and interpolation: lit pixels, the 18 channels, and row 0 at the top (the
// floor, object 0, fills the bottom row; the top row is sky).
inline void expectEveryTechniqueRendersTopRowFirst(const DrawFrame& draw) {
  forEveryTechniqueAndInterpolation([&](const scene::Scene& s, const RasterOptions& options, const std::string& what) {
    const RasterResult r = draw(s, options);
    std::size_t covered = 0;
    for (int y = 0; y < 90; ++y)
      for (int x = 0; x < 160; ++x) covered += r.image.at(x, y, 3) > 0;
    EXPECT_GT(covered, 1000u) << what;
    ASSERT_EQ(r.image.channelCount(), 18) << what;
    EXPECT_EQ(r.image.at(80, 89, r.image.channel("id")), 0.0f) << what;
    EXPECT_EQ(r.image.at(80, 0, 3), 0.0f) << what;
    EXPECT_EQ(r.image.at(80, 0, r.image.channel("id")), -1.0f) << what;
    EXPECT_GT(r.stats.frameMs, 0.0) << what;
  });
}

}  // namespace valo::realtime::test
