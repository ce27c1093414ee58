// The OpenGL backend (Mesa's llvmpipe in CI, a GPU elsewhere) against the ray-cast of the same
// technique, with the software rasterizer's bounds, and against the software rasterizer.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/gl/gl_rasterizer.hpp"
#include "realtime/shader_log.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/raycast_agreement.hpp"
#include "tests/realtime/visibility_agreement.hpp"
#include "tests/realtime/visibility_scenes.hpp"

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

class GlMatchesRayCast : public ::testing::TestWithParam<std::tuple<std::string, Shading>> {};

TEST_P(GlMatchesRayCast, AndAgreesWithSoft) {
  const fs::path file = fs::path(VALO_DATA_DIR) / "scenes" / std::get<0>(GetParam());
  const Shading shading = std::get<1>(GetParam());
  const scene::Scene s = scene::loadScene(file, scene::DataPath({VALO_SHARED_MESHES}));
  RasterOptions options;
  options.shading = shading;
  const scene::Image gl = gl::GlRasterizer(s, options).render().image;
  const scene::Image soft = rasterize(s, options).image;
  const std::string what = file.filename().string() + " " + shadingName(shading);
  // The driver transforms vertices in float (valo in double), so its snapped vertices can land one
  // 1/256 px step away from valo's: edges may move by 2/256 px. It also interpolates from its
  // snapped vertices.
  expectMatchesRayCast(s, shading, gl, what + " (gl)", 2.0 / 256, true);
  expectMatchesRayCast(s, shading, soft, what + " (soft)");

  // GL against soft, to the same bounds (max 2e-4, mean 2e-6 where both cover, away from edges
  // that snapping moves), the reference deciding where those edges are.
  expectMatchesRayCast(s, shading, gl, what + " (gl against soft)", 2.0 / 256, true, &soft);
}

// The visibility contract (scene/visibility.hpp) through glCullFace and gl_FrontFacing: the same
// objects as the ray-cast of each technique under every cull mode, two-sided or not, and the
// realtime bounds on values under the default culling.
TEST(GlBackend, VisibilityContractMatchesTheRayCast) {
  for (const scene::CullMode cull : {scene::CullMode::Back, scene::CullMode::Front, scene::CullMode::None})
    for (const bool twoSided : {false, true})
      for (const test::VisibilityScene& v : test::visibilityScenes(cull, twoSided))
        for (const Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
          const std::string what = fmt::format("{} {} cull {}{}", v.name, shadingName(shading),
                                               scene::cullModeName(cull), twoSided ? " two-sided" : "");
          RasterOptions options;
          options.shading = shading;
          options.aov = true;
          const scene::Image gl = gl::GlRasterizer(v.scene, options).render().image;
          if (cull == scene::CullMode::Back) expectMatchesRayCast(v.scene, shading, gl, what, 2.0 / 256, true);
          reference::ReferenceOptions ray;
          ray.surface = surfaceOf(shading), ray.aov = true;
          EXPECT_EQ(test::unexplainedIdDifferences(reference::renderReference(v.scene, ray).image, gl, what), 0u)
              << what;
        }
}

INSTANTIATE_TEST_SUITE_P(DataScenes, GlMatchesRayCast,
                         ::testing::Combine(::testing::ValuesIn(kDataScenes),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         sceneAndShadingName);

TEST(GlBackend, EveryTechniqueAndInterpolationRenders) {
  const scene::Scene s = scene::loadScene(fs::path(VALO_DATA_DIR) / "scenes" / "multi-object.json", scene::DataPath());
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Unlit, Shading::Wireframe})
    for (Interpolation interpolation : {Interpolation::Perspective, Interpolation::Screen}) {
      RasterOptions options;
      options.shading = shading;
      options.interpolation = interpolation;
      options.aov = true;
      options.width = 160, options.height = 90;
      const RasterResult r = gl::GlRasterizer(s, options).render();
      std::size_t covered = 0;
      for (int y = 0; y < 90; ++y)
        for (int x = 0; x < 160; ++x) covered += r.image.at(x, y, 3) > 0;
      EXPECT_GT(covered, 1000u) << shadingName(shading);
      EXPECT_EQ(r.image.channelCount(), 18);
      // Row 0 is the top: the floor (object 0) fills the bottom row, the sky the top one.
      EXPECT_EQ(r.image.at(80, 89, r.image.channel("id")), 0.0f) << shadingName(shading);
      EXPECT_EQ(r.image.at(80, 0, 3), 0.0f) << shadingName(shading);
    }
}

}  // namespace
}  // namespace valo::realtime

namespace {

// The shader log of a program with a user's lighting function: each driver's format, each part
// of the program, and lines that are not a location, named as docs/external-renderers.md says.
TEST(ShaderLog, EachDriversLinesAreNamedByTheirFile) {
  using valo::realtime::kInterfaceLine;
  using valo::realtime::kStageLine;
  using valo::realtime::shaderLogByFile;
  const std::string mesa = "1:17(5): error: `x' undeclared\n0:" + std::to_string(kStageLine + 48) +
                           "(12): error: no function with name 'shade'\n0:" + std::to_string(kInterfaceLine + 2) +
                           "(1): warning: unused\nplain text\n";
  EXPECT_EQ(shaderLogByFile(mesa, "mine.glsl", "raster.frag"),
            "  mine.glsl:17: error: `x' undeclared\n"
            "  raster.frag:49: error: no function with name 'shade'\n"
            "  lighting_interface.glsl:3: warning: unused\n"
            "  plain text\n");
  const std::string nvidia = "0(17) : error C1008: undefined variable \"x\"\n" + std::string(1, '\0');
  EXPECT_EQ(shaderLogByFile(nvidia, "mine.glsl", "raster.vert"),
            "  mine.glsl:17: error C1008: undefined variable \"x\"\n");
  // glslang, for the Vulkan backend (the source named "0").
  const std::string glslang = "ERROR: 0:17: 'x' : undeclared identifier\nWARNING: 0:" + std::to_string(kStageLine + 3) +
                              ": '' : unused\nERROR: 1 compilation errors.\n";
  EXPECT_EQ(shaderLogByFile(glslang, "mine.glsl", "raster.frag"),
            "  mine.glsl:17: error: 'x' : undeclared identifier\n"
            "  raster.frag:4: warning: '' : unused\n"
            "  ERROR: 1 compilation errors.\n");
}

}  // namespace
