#include "scene/image_io.hpp"

#include <algorithm>
#include <cmath>

#include <OpenImageIO/imageio.h>
#include <fmt/format.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::scene {
namespace {

void writeWith(const std::filesystem::path& file, const char* format, const OIIO::ImageSpec& spec,
               OIIO::TypeDesc type, const void* data) {
  writeAtomically(file, [&](const std::filesystem::path& temporary) {
    auto out = OIIO::ImageOutput::create(format);
    if (!out) throw InputError(fmt::format("{}: no {} writer: {}", file.string(), format, OIIO::geterror()));
    if (!out->open(temporary.string(), spec) || !out->write_image(type, data) || !out->close())
      throw InputError(fmt::format("{}: cannot write: {}", file.string(), out->geterror()));
  });
}

}  // namespace

float srgbFromLinear(float x) {
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float linearFromSrgb(float x) { return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f); }

void writeExr(const Image& image, const std::filesystem::path& file) {
  OIIO::ImageSpec spec(image.width(), image.height(), image.channelCount(), OIIO::TypeDesc::FLOAT);
  spec.channelnames = image.channels();
  const int a = image.channel("A");
  spec.alpha_channel = a;
  const int z = image.channel("Z");
  spec.z_channel = z;
  spec.attribute("compression", "zip");
  for (const auto& [key, value] : image.metadata) spec.attribute(key, value);
  writeWith(file, "openexr", spec, OIIO::TypeDesc::FLOAT, image.pixels().data());
}

void writePng(const Image& image, const std::filesystem::path& file, PngValues values) {
  const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B");
  std::vector<unsigned char> rgb(std::size_t(image.width()) * image.height() * 3);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const int channel = (c == 0 ? r : c == 1 ? g : b);
        float v = channel < 0 ? 0.0f : image.at(x, y, channel);
        v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
        rgb[(std::size_t(y) * image.width() + x) * 3 + c] =
            static_cast<unsigned char>(std::lround((values == PngValues::Linear ? srgbFromLinear(v) : v) * 255.0f));
      }
  OIIO::ImageSpec spec(image.width(), image.height(), 3, OIIO::TypeDesc::UINT8);
  spec.attribute("oiio:ColorSpace", "sRGB");
  // zlib's fastest level: display PNGs are for looking at, and level 6 costs 3x the time for
  // files about a fifth smaller.
  spec.attribute("png:compressionLevel", 1);
  writeWith(file, "png", spec, OIIO::TypeDesc::UINT8, rgb.data());
}

LoadedImage readImage(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw InputError(fmt::format("{}: no such file", file.string()));
  auto in = OIIO::ImageInput::open(file.string());
  if (!in) throw InputError(fmt::format("{}: cannot read image: {}", file.string(), OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.depth > 1) throw InputError(fmt::format("{}: volume images are not supported", file.string()));
  std::vector<std::string> names = spec.channelnames;
  // A file without channel names (rare; OpenImageIO names most) gets positional ones.
  for (int c = 0; c < spec.nchannels; ++c)
    if (names[c].empty()) names[c] = fmt::format("channel{}", c);
  LoadedImage loaded{Image(spec.width, spec.height, names), spec.get_string_attribute("oiio:ColorSpace")};
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, loaded.image.pixels().data()))
    throw InputError(fmt::format("{}: cannot read image: {}", file.string(), in->geterror()));
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING) loaded.image.metadata[p.name().string()] = p.get_string();
  in->close();
  return loaded;
}

}  // namespace valo::scene
