#pragma once
// valo's image: linear float channels, interleaved, row 0 at the top (docs/conventions.md, "Images").
// Colour is R, G, B; A is coverage (1 where a surface was hit or covered, 0 for background); any
// further channels are AOVs (scene/frame_channels.hpp). Channels are found by name:
// EXR files store them by name, and a read may list them in another order than they were written.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scene/big_array.hpp"

namespace valo::scene {

class Image {
 public:
  Image() = default;
  Image(int width, int height, std::vector<std::string> channels = {"R", "G", "B", "A"});

  int width() const { return width_; }
  int height() const { return height_; }
  int channelCount() const { return static_cast<int>(channels_.size()); }
  const std::vector<std::string>& channels() const { return channels_; }
  // Index of the named channel, or -1.
  int channel(std::string_view name) const;

  float& at(int x, int y, int c) { return pixels_[index(x, y, c)]; }
  float at(int x, int y, int c) const { return pixels_[index(x, y, c)]; }
  float* row(int y) { return pixels_.data() + std::size_t(y) * width_ * channelCount(); }
  const float* row(int y) const { return pixels_.data() + std::size_t(y) * width_ * channelCount(); }
  // Interleaved values, row-major; image-sized buffers use huge pages (scene/big_array.hpp).
  using Pixels = std::vector<float, BigAllocator<float>>;
  Pixels& pixels() { return pixels_; }
  const Pixels& pixels() const { return pixels_; }

  // String attributes stored in the file's header (e.g. "valo:leaks").
  std::map<std::string, std::string> metadata;

 private:
  std::size_t index(int x, int y, int c) const { return (std::size_t(y) * width_ + x) * channels_.size() + c; }

  int width_ = 0;
  int height_ = 0;
  std::vector<std::string> channels_;
  Pixels pixels_;
};

}  // namespace valo::scene
