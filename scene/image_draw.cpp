#include "scene/image_draw.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"

namespace valo::scene {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

}  // namespace

std::vector<Rgb> colormap(std::string_view name, int samples) {
  if (std::find(kColormapNames.begin(), kColormapNames.end(), name) == kColormapNames.end())
    throw InputError(fmt::format("colormap '{}': unknown (known: {})", name, fmt::join(kColormapNames, ", ")));
  OIIO::ImageBuf ramp(OIIO::ImageSpec(samples, 1, 1, OIIO::TypeDesc::FLOAT));
  for (int i = 0; i < samples; ++i) {
    const float v = samples > 1 ? float(i) / float(samples - 1) : 0.0f;
    ramp.setpixel(i, 0, &v);
  }
  const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(ramp, 0, name);
  if (mapped.has_error()) throw std::runtime_error(fmt::format("colormap '{}': {}", name, mapped.geterror()));
  std::vector<Rgb> table(static_cast<std::size_t>(samples));
  for (int i = 0; i < samples; ++i) mapped.getpixel(i, 0, table[std::size_t(i)].data(), 3);
  return table;
}

void drawText(Image& image, int x, int y, std::string_view text, int size, Rgb colour, TextAlign align) {
  if (!std::filesystem::exists(kFont))
    throw std::runtime_error(fmt::format("cannot draw text: {} is missing (Debian package fonts-dejavu-core)", kFont));
  // Text wholly outside the image draws nothing; OpenImageIO 2.4's render_text asserts on it.
  const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size, kFont);
  const int w = box.defined() ? box.width() : size * int(text.size());
  if (x + w < 0 || x - w >= image.width() || y + 2 * size < 0 || y - size >= image.height()) return;
  OIIO::ImageSpec spec(image.width(), image.height(), image.channelCount(), OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buffer(spec, image.pixels().data());  // draws in place
  std::vector<float> c(std::size_t(image.channelCount()), 1.0f);
  for (int i = 0; i < 3 && i < image.channelCount(); ++i) c[std::size_t(i)] = colour[std::size_t(i)];
  const auto alignX = align == TextAlign::Left     ? OIIO::ImageBufAlgo::TextAlignX::Left
                      : align == TextAlign::Center ? OIIO::ImageBufAlgo::TextAlignX::Center
                                                   : OIIO::ImageBufAlgo::TextAlignX::Right;
  if (!OIIO::ImageBufAlgo::render_text(buffer, x, y, text, size, kFont, c, alignX, OIIO::ImageBufAlgo::TextAlignY::Top))
    throw std::runtime_error(fmt::format("cannot draw text: {}", buffer.geterror()));
}

}  // namespace valo::scene
