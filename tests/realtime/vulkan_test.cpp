// The Vulkan backend (lavapipe in CI, a GPU's driver elsewhere) against the ray-cast of the same
// technique with the GL backend's bounds, against the GL backend on the same machine, and its
// validation: every test runs with VK_LAYER_KHRONOS_validation (VALO_VULKAN_VALIDATION=1, set by
// tests/CMakeLists.txt), and any message it gives fails the frame.
#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/vulkan/vulkan_context.hpp"
#include "realtime/vulkan/vulkan_rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/driver_backend_checks.hpp"
#include "tests/realtime/hybrid_checks.hpp"
#include "tests/realtime/raycast_agreement.hpp"
#ifdef VALO_HAS_GL
#include "realtime/gl/gl_rasterizer.hpp"
#endif

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

RasterResult drawVulkan(const scene::Scene& s, const RasterOptions& options) {
  return vulkan::VulkanRasterizer(s, options).render();
}

class VulkanMatchesRayCast : public ::testing::TestWithParam<std::tuple<std::string, Shading>> {};

TEST_P(VulkanMatchesRayCast, AndAgreesWithGl) {
  const fs::path file = fs::path(VALO_DATA_DIR) / "scenes" / std::get<0>(GetParam());
  const Shading shading = std::get<1>(GetParam());
  const scene::Scene s = scene::loadScene(file, scene::DataPath({VALO_SHARED_MESHES}));
  RasterOptions options;
  options.shading = shading;
  const scene::Image vk = drawVulkan(s, options).image;
  const std::string what = file.filename().string() + " " + shadingName(shading);
  // The GL backend's bounds (tests/realtime/gl_test.cpp): a driver snaps vertices transformed in
  // float, so edges may move by 2/256 px, and interpolates from its snapped vertices.
  expectMatchesRayCast(s, shading, vk, what + " (vulkan)", 2.0 / 256, true);
#ifdef VALO_HAS_GL
  // Vulkan against GL on the same machine, to the bounds either meets against the reference:
  // coverage differs only within the snapping distance of an edge, values by at most 2e-4 (mean
  // 2e-6) inside. Their errors are not the same: two GLSL compilers round differently (glslang
  // then the driver, against the GL driver alone), so the two can differ by more than either's
  // error, up to their sum (measured: 1.6x the larger at most, over the data scenes).
  const scene::Image gl = gl::GlRasterizer(s, options).render().image;
  expectMatchesRayCast(s, shading, gl, what + " (gl)", 2.0 / 256, true);
  expectMatchesRayCast(s, shading, vk, what + " (vulkan against gl)", 2.0 / 256, true, &gl);
#endif
}

INSTANTIATE_TEST_SUITE_P(DataScenes, VulkanMatchesRayCast,
                         ::testing::Combine(::testing::ValuesIn(kDataScenes),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         sceneAndShadingName);
// The thesis' literal definitions through the pipeline, to the driver bounds of the data scenes.
class VulkanVariantMatchesRayCast : public ::testing::TestWithParam<std::tuple<int, Shading>> {};

TEST_P(VulkanVariantMatchesRayCast, OnTheSphereAndTheMeshes) {
  expectVariantMatchesRayCast(drawVulkan, std::get<0>(GetParam()), std::get<1>(GetParam()), 2.0 / 256, true);
}

INSTANTIATE_TEST_SUITE_P(ThesisVariants, VulkanVariantMatchesRayCast,
                         ::testing::Combine(::testing::Range(0, 3),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         variantAndShadingName);

INSTANTIATE_TEST_SUITE_P(Hybrid, VulkanMatchesRayCast,
                         ::testing::Combine(::testing::Values("thesis-hybrid.json"), ::testing::Values(Shading::Scene)),
                         sceneAndShadingName);

TEST(VulkanHybrid, EachObjectIsDrawnWithItsTechnique) {
  test::expectEachObjectDrawnWithItsTechnique(drawVulkan, "vulkan", 2.0 / 256, true);
}

// The visibility contract through the pipelines' cull modes and gl_FrontFacing under the
// y-flipped viewport.
TEST(VulkanBackend, VisibilityContractMatchesTheRayCast) { test::expectVisibilityContract(drawVulkan); }

TEST(VulkanBackend, EveryTechniqueAndInterpolationRendersTopRowFirst) {
  test::expectEveryTechniqueRendersTopRowFirst(drawVulkan);
}

#ifdef VALO_HAS_GL
// Every technique and interpolation, unlit and wireframe included, draws GL's pixels on the same
// machine, to the float rounding of two compilers of one GLSL (and edges a snapped vertex moves).
TEST(VulkanBackend, EveryTechniqueAndInterpolationDrawsGlsPixels) {
  test::forEveryTechniqueAndInterpolation(
      [](const scene::Scene& s, const RasterOptions& options, const std::string& what) {
        const scene::Image vk = drawVulkan(s, options).image, gl = gl::GlRasterizer(s, options).render().image;
        ASSERT_EQ(vk.pixels().size(), gl.pixels().size()) << what;
        std::size_t differ = 0;
        for (std::size_t i = 0; i < gl.pixels().size(); ++i)
          differ += !(std::abs(gl.pixels()[i] - vk.pixels()[i]) <= 1e-4f * std::max(1.0f, std::abs(gl.pixels()[i])));
        EXPECT_LT(differ, gl.pixels().size() / 100) << what << ": values that differ from GL's";
      });
}
#endif

// The tests' validation is real: the layer is on, and a misuse of the API it reports becomes an
// error instead of passing unseen.
TEST(VulkanBackend, ValidationIsOnAndAMessageIsAnError) {
  ASSERT_STREQ(std::getenv("VALO_VULKAN_VALIDATION"), "1") << "tests/CMakeLists.txt sets it for every test";
  const vulkan::VulkanContext context;
  ASSERT_TRUE(context.validating());
  EXPECT_NO_THROW(context.checkValidation("after making the device"));
  // VUID-VkBufferCreateInfo-size-00912: a buffer's size must be greater than 0.
  try {
    const vk::raii::Buffer empty(context.device(), vk::BufferCreateInfo({}, 0, vk::BufferUsageFlagBits::eVertexBuffer));
  } catch (const vk::SystemError&) {
  }
  try {
    context.checkValidation("after a zero-sized buffer");
    ADD_FAILURE() << "the validation layer's message was not caught";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("VUID-VkBufferCreateInfo-size-00912"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(context.checkValidation("once the message was reported"));
}

TEST(VulkanBackend, AnImpossibleDeviceIndexIsUnavailableAndSaysWhy) {
  ASSERT_EQ(setenv("VALO_VULKAN_DEVICE", "99", 1), 0);
  try {
    const vulkan::VulkanContext context;
    ADD_FAILURE() << "device 99 was accepted: " << context.description();
  } catch (const vulkan::VulkanUnavailable& e) {
    EXPECT_EQ(std::string(e.what()).rfind("no Vulkan device: VALO_VULKAN_DEVICE=\"99\" is not one of", 0), 0u)
        << e.what();
  }
  ASSERT_EQ(unsetenv("VALO_VULKAN_DEVICE"), 0);
  EXPECT_NO_THROW(vulkan::VulkanContext());
}

}  // namespace
}  // namespace valo::realtime
