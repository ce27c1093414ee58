// The EXR reader on OpenEXR's core library against OpenImageIO's reader (OpenEXR's C++ library):
// the same files, written here by OpenImageIO in each compression and pixel type, must give the
// same bits under every channel name.
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "scene/error.hpp"
#include "scene/exr_reader.hpp"
#include "tests/scratch.hpp"

namespace valo::scene {
namespace {

namespace fs = std::filesystem;

struct Written {
  fs::path file;
  std::vector<std::string> channels;
};

// A w x h image of `channels` with random values in ±1e3 and IEEE specials, written by
// OpenImageIO as `type` with `compression`, its data window starting at (x0, y0), tiled when
// `tile` > 0.
Written writeWithOiio(const std::string& name, int w, int h, std::vector<std::string> channels, OIIO::TypeDesc type,
                      const std::string& compression, int x0 = 0, int y0 = 0, int tile = 0) {
  OIIO::ImageSpec spec(w, h, int(channels.size()), type);
  spec.channelnames = channels;
  spec.x = x0, spec.y = y0;
  spec.attribute("compression", compression);
  spec.attribute("valo:note", "written by the test");
  if (tile > 0) spec.tile_width = spec.tile_height = tile;
  std::vector<float> values(std::size_t(w) * h * channels.size());
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  for (float& v : values) v = u(rng);
  const float specials[] = {0.0f,
                            -0.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            1e-30f,
                            6e-8f,
                            65504.0f};
  for (std::size_t i = 0; i < std::size(specials) && i * 7 < values.size(); ++i) values[i * 7] = specials[i];
  const fs::path file = test::scratchPath(name + ".exr");
  auto out = OIIO::ImageOutput::create("openexr");
  EXPECT_TRUE(out && out->open(file.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, values.data()) &&
              out->close())
      << (out ? out->geterror() : OIIO::geterror());
  return {file, channels};
}

struct OiioImage {
  std::vector<std::string> channels;
  int width = 0, height = 0;
  std::vector<float> values;
};
OiioImage readWithOiio(const fs::path& file) {
  auto in = OIIO::ImageInput::open(file.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  OiioImage image{spec.channelnames, spec.width, spec.height,
                  std::vector<float>(std::size_t(spec.width) * spec.height * spec.nchannels)};
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.values.data())) << in->geterror();
  return image;
}

void expectSameAsOiio(const Written& written) {
  const std::optional<LoadedImage> core = readScanlineExr(written.file, 0);
  ASSERT_TRUE(core) << written.file << ": left to OpenImageIO";
  const OiioImage oiio = readWithOiio(written.file);
  const Image& image = core->image;
  ASSERT_EQ(image.width(), oiio.width);
  ASSERT_EQ(image.height(), oiio.height);
  ASSERT_EQ(image.channelCount(), int(oiio.channels.size()));
  for (int c = 0; c < int(oiio.channels.size()); ++c) {
    const int mine = image.channel(oiio.channels[std::size_t(c)]);
    ASSERT_GE(mine, 0) << "channel " << oiio.channels[std::size_t(c)] << " missing";
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) {
        const float theirs = oiio.values[(std::size_t(y) * oiio.width + x) * oiio.channels.size() + c];
        const float ours = image.at(x, y, mine);
        ASSERT_EQ(std::bit_cast<std::uint32_t>(ours), std::bit_cast<std::uint32_t>(theirs))
            << written.file << " " << oiio.channels[std::size_t(c)] << " at " << x << "," << y << ": " << ours
            << " vs OpenImageIO's " << theirs;
      }
  }
  EXPECT_EQ(core->encoding, "Linear");
  EXPECT_EQ(image.metadata.at("valo:note"), "written by the test");
}

const std::vector<std::string> kAovChannels = {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "id"};

TEST(ExrReader, FloatAndHalfInEveryLosslessCompressionMatchOpenImageIO) {
  for (const char* compression : {"none", "rle", "zips", "zip", "piz", "pxr24"})
    for (const OIIO::TypeDesc type : {OIIO::TypeDesc::FLOAT, OIIO::TypeDesc::HALF}) {
      SCOPED_TRACE(std::string(compression) + " " + type.c_str());
      expectSameAsOiio(writeWithOiio(std::string("lossless-") + compression + "-" + type.c_str(), 53, 41, kAovChannels,
                                     type, compression));
    }
}

TEST(ExrReader, LossyCompressionsDecodeAsOpenImageIODoes) {
  for (const char* compression : {"b44", "b44a", "dwaa", "dwab"}) {
    SCOPED_TRACE(compression);
    expectSameAsOiio(writeWithOiio(std::string("lossy-") + compression, 70, 37, {"R", "G", "B", "A"},
                                   OIIO::TypeDesc::HALF, compression));
  }
}

TEST(ExrReader, DataWindowAwayFromTheOriginAndFourHalfChannels) {
  // Four half channels R, G, B, A: the case where OpenEXR 3.1's interleaving fast path would
  // ignore the channel pointers.
  expectSameAsOiio(writeWithOiio("window", 64, 48, {"R", "G", "B", "A"}, OIIO::TypeDesc::HALF, "zip", 17, -5));
}

TEST(ExrReader, ColourAndCoverageComeFirst) {
  const Written w = writeWithOiio("order", 8, 4, {"Z", "A", "B", "G", "R", "id"}, OIIO::TypeDesc::FLOAT, "zip");
  const std::optional<LoadedImage> core = readScanlineExr(w.file, 0);
  ASSERT_TRUE(core);
  const std::vector<std::string> channels = core->image.channels();
  ASSERT_EQ(channels.size(), 6u);
  EXPECT_EQ(std::vector<std::string>(channels.begin(), channels.begin() + 4),
            (std::vector<std::string>{"R", "G", "B", "A"}));
}

TEST(ExrReader, TiledFilesAreLeftToOpenImageIO) {
  const Written w = writeWithOiio("tiled", 40, 30, {"R", "G", "B"}, OIIO::TypeDesc::FLOAT, "zip", 0, 0, 16);
  EXPECT_TRUE(isExrFile(w.file));
  EXPECT_FALSE(readScanlineExr(w.file, 0));
  const LoadedImage loaded = readImage(w.file);  // through OpenImageIO
  EXPECT_EQ(loaded.image.width(), 40);
  EXPECT_EQ(loaded.image.channelCount(), 3);
}

TEST(ExrReader, TruncatedAndOversizedFilesAreInputErrorsNamingTheFile) {
  const Written w = writeWithOiio("whole", 64, 64, {"R", "G", "B", "A"}, OIIO::TypeDesc::FLOAT, "zip");
  std::ifstream in(w.file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  for (const std::size_t keep : {bytes.size() / 2, bytes.size() - 100, std::size_t(40)}) {
    const fs::path cut = test::scratchPath("cut.exr");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(keep));
    try {
      readImage(cut);
      ADD_FAILURE() << "a file cut to " << keep << " of " << bytes.size() << " bytes was read";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(cut.string() + ": ", 0), 0u) << e.what();
    }
  }
  try {
    readImage(w.file, 64 * 64 - 1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("more than --max-pixels 4095"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace valo::scene
