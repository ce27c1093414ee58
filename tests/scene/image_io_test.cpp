// EXR round trips bit for bit; PNG is sRGB-encoded; writes are atomic.
#include <bit>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/image_io.hpp"
#include "tests/scratch.hpp"

namespace valo::scene {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path d = test::scratchPath("image-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::size_t filesIn(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(ImageIo, ExrRoundTripIsBitExactWithAovsAndMetadata) {
  Image img(37, 23, {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "id"});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  for (float& v : img.pixels()) v = u(rng);
  const float specials[] = {0.0f,
                            -0.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::denorm_min(),
                            std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::quiet_NaN(),
                            1e-30f};
  for (std::size_t i = 0; i < std::size(specials); ++i) img.pixels()[i * 13] = specials[i];
  img.metadata["valo:leaks"] = "0";
  img.metadata["valo:surface"] = "exact";

  const fs::path dir = tempDir("exr");
  writeExr(img, dir / "a.exr");
  const LoadedImage back = readImage(dir / "a.exr");
  ASSERT_EQ(back.image.width(), 37);
  ASSERT_EQ(back.image.height(), 23);
  // EXR keeps channels by name, not in order: compare each channel under its name.
  ASSERT_EQ(back.image.channelCount(), img.channelCount());
  for (int c = 0; c < img.channelCount(); ++c) {
    const int d = back.image.channel(img.channels()[c]);
    ASSERT_GE(d, 0) << "channel " << img.channels()[c] << " missing";
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const float a = img.at(x, y, c), b = back.image.at(x, y, d);
        if (std::isnan(a))
          EXPECT_TRUE(std::isnan(b)) << img.channels()[c] << " at " << x << "," << y;
        else
          EXPECT_EQ(std::bit_cast<std::uint32_t>(a), std::bit_cast<std::uint32_t>(b))
              << img.channels()[c] << " at " << x << "," << y << ": " << a << " vs " << b;
      }
  }
  EXPECT_EQ(back.image.metadata.at("valo:leaks"), "0");
  EXPECT_EQ(back.image.metadata.at("valo:surface"), "exact");
  EXPECT_EQ(filesIn(dir), 1u) << "no temporary file left behind";
}

TEST(ImageIo, PngIsClampedSrgbEightBit) {
  Image img(4, 1);
  const float linear[] = {0.0f, 0.5f, 1.0f, 7.0f};
  for (int x = 0; x < 4; ++x)
    for (int c = 0; c < 3; ++c) img.at(x, 0, c) = linear[x];
  const fs::path dir = tempDir("png");
  writePng(img, dir / "a.png");
  const LoadedImage back = readImage(dir / "a.png");
  ASSERT_EQ(back.image.channelCount(), 3);
  // IEC 61966-2-1: 0.5 linear encodes to 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354, i.e. 188/255.
  const float expected[] = {0.0f, 188.0f / 255.0f, 1.0f, 1.0f};
  for (int x = 0; x < 4; ++x) EXPECT_NEAR(back.image.at(x, 0, 0), expected[x], 1e-6) << "pixel " << x;
  EXPECT_NEAR(linearFromSrgb(srgbFromLinear(0.5f)), 0.5f, 1e-6);
}

TEST(ImageIo, FailedWriteKeepsTheEarlierFileAndLeavesNoTemporary) {
  const fs::path dir = tempDir("atomic");
  writeTextAtomically(dir / "results.json", "old");
  EXPECT_THROW(writeAtomically(dir / "results.json",
                               [](const fs::path& temporary) {
                                 std::ofstream(temporary) << "half-writ";
                                 throw std::runtime_error("interrupted");
                               }),
               std::runtime_error);
  std::ifstream in(dir / "results.json");
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "old");
  EXPECT_EQ(filesIn(dir), 1u);
}

TEST(ImageIo, WritingIntoAMissingFolderIsAnInputError) {
  const fs::path target = test::scratchPath("no-such-folder") / "x.exr";
  try {
    writeExr(Image(2, 2), target);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(ImageIo, UnreadableImagesAreInputErrors) {
  const fs::path dir = tempDir("bad");
  std::ofstream(dir / "bad.exr") << "not an exr";
  EXPECT_THROW(readImage(dir / "bad.exr"), InputError);
  EXPECT_THROW(readImage(dir / "missing.exr"), InputError);
}

}  // namespace
}  // namespace valo::scene
