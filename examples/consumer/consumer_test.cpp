// An engine team's test, written against valo's installed facade and matchers only.
#include <filesystem>

#include <gtest/gtest.h>

#include <valo/testing.hpp>
#include <valo/valo.hpp>

namespace {

TEST(Consumer, PhongShadingPassesItsGateAgainstTheExactReference) {
  const valo::scene::Scene scene = valo::loadScene(VALO_SCENE);
  valo::RasterOptions options;
  options.shading = valo::Shading::Phong;
  const valo::scene::Image frame = valo::rasterize(scene, options);
  EXPECT_THAT(frame, valo::testing::MatchesReference(scene, "interior.max<0.2,interior.rmse<0.01"));

  const valo::scene::Image reference = valo::renderReference(scene);
  const valo::GateResult tight = valo::evaluateGate(valo::compareImages(reference, frame), "interior.max<1e-9");
  EXPECT_FALSE(tight.passed);
  ASSERT_EQ(tight.failures.size(), 1u);
  EXPECT_NE(tight.failures[0].find("interior.max<1e-9: "), std::string::npos) << tight.failures[0];
}

TEST(Consumer, ImagesRoundTripThroughExr) {
  const valo::scene::Image reference = valo::renderReference(valo::loadScene(VALO_SCENE));
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "valo-consumer.exr";
  valo::writeImage(file, reference);
  EXPECT_THAT(valo::readImage(file), valo::testing::PassesGate(reference, "all.max<=0"));
}

TEST(Consumer, BadInputIsAnInputError) { EXPECT_THROW(valo::loadScene("no-such-scene.json"), valo::InputError); }

}  // namespace
