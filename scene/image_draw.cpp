#include "scene/image_draw.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"
#include "scene/oiio_module.hpp"

namespace valo::scene {
namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

}  // namespace

std::vector<Rgb> colormap(std::string_view name, int samples) {
  if (std::find(kColormapNames.begin(), kColormapNames.end(), name) == kColormapNames.end())
    throw InputError(fmt::format("colormap '{}': unknown (known: {})", name, fmt::join(kColormapNames, ", ")));
  std::vector<Rgb> table(static_cast<std::size_t>(samples));
  const std::string error = oiio::functions().colormap(std::string(name).c_str(), samples, table.data()->data());
  if (!error.empty()) throw std::runtime_error(fmt::format("colormap '{}': {}", name, error));
  return table;
}

void drawText(Image& image, int x, int y, std::string_view text, int size, Rgb colour, TextAlign align) {
  if (!std::filesystem::exists(kFont))
    throw std::runtime_error(fmt::format("cannot draw text: {} is missing (Debian package fonts-dejavu-core)", kFont));
  std::vector<float> c(std::size_t(image.channelCount()), 1.0f);
  for (int i = 0; i < 3 && i < image.channelCount(); ++i) c[std::size_t(i)] = colour[std::size_t(i)];
  const auto alignment = align == TextAlign::Left     ? oiio::Align::Left
                         : align == TextAlign::Center ? oiio::Align::Center
                                                      : oiio::Align::Right;
  const std::string error =
      oiio::functions().drawText(image.pixels().data(), image.width(), image.height(), image.channelCount(), x, y,
                                 std::string(text).c_str(), size, kFont, c.data(), alignment);
  if (!error.empty()) throw std::runtime_error(fmt::format("cannot draw text: {}", error));
}

}  // namespace valo::scene
