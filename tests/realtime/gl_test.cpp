// The OpenGL backend (Mesa's llvmpipe in CI, a GPU elsewhere) against the ray-cast of the same
// technique, with the software rasterizer's bounds, and against the software rasterizer.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/gl/gl_rasterizer.hpp"
#include "realtime/shader_log.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/driver_backend_checks.hpp"
#include "tests/realtime/hybrid_checks.hpp"
#include "tests/realtime/raycast_agreement.hpp"

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

RasterResult drawGl(const scene::Scene& s, const RasterOptions& options) {
  return gl::GlRasterizer(s, options).render();
}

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

// The visibility contract through glCullFace and gl_FrontFacing.
TEST(GlBackend, VisibilityContractMatchesTheRayCast) { test::expectVisibilityContract(drawGl); }

TEST(GlHybrid, EachObjectIsDrawnWithItsTechnique) {
  test::expectEachObjectDrawnWithItsTechnique(drawGl, "gl", 2.0 / 256, true);
}

INSTANTIATE_TEST_SUITE_P(DataScenes, GlMatchesRayCast,
                         ::testing::Combine(::testing::ValuesIn(kDataScenes),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         sceneAndShadingName);
// The thesis' literal definitions through the pipeline, to the driver bounds of the data scenes.
class GlVariantMatchesRayCast : public ::testing::TestWithParam<std::tuple<int, Shading>> {};

TEST_P(GlVariantMatchesRayCast, OnTheSphereAndTheMeshes) {
  expectVariantMatchesRayCast(drawGl, std::get<0>(GetParam()), std::get<1>(GetParam()), 2.0 / 256, true);
}

INSTANTIATE_TEST_SUITE_P(ThesisVariants, GlVariantMatchesRayCast,
                         ::testing::Combine(::testing::Range(0, 3),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         variantAndShadingName);

INSTANTIATE_TEST_SUITE_P(Hybrid, GlMatchesRayCast,
                         ::testing::Combine(::testing::Values("thesis-hybrid.json"), ::testing::Values(Shading::Scene)),
                         sceneAndShadingName);

TEST(GlBackend, EveryTechniqueAndInterpolationRendersTopRowFirst) {
  test::expectEveryTechniqueRendersTopRowFirst(drawGl);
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
