#include "scene/image.hpp"

#include <algorithm>

#include "scene/frame_channels.hpp"

namespace valo::scene {

Image::Image(int width, int height, std::vector<std::string> channels)
    : width_(width),
      height_(height),
      channels_(std::move(channels)),
      pixels_(std::size_t(width) * height * channels_.size(), 0.0f) {}

std::vector<std::string> frameChannels(bool aov) {
  std::vector<std::string> c;
  for (const auto& [channel, name] : kFrameChannelNames)
    if (aov || offset(channel) <= offset(FrameChannel::A)) c.emplace_back(name);
  return c;
}

int Image::channel(std::string_view name) const {
  const auto it = std::find(channels_.begin(), channels_.end(), name);
  return it == channels_.end() ? -1 : static_cast<int>(it - channels_.begin());
}

}  // namespace valo::scene
