#pragma once
// A reference and a test image prepared for comparison: the same size, colour as linear planar
// float planes (one contiguous plane per channel, so every metric streams through memory and
// vectorizes), Rec. 709 luminance, and each pixel's mask from the two coverage channels.

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "scene/big_array.hpp"
#include "scene/check.hpp"
#include "scene/enum_names.hpp"
#include "scene/image.hpp"

namespace valo::compare {

// Which pixels a metric covers (docs/compare.md, "Masks"). Interior: covered in both images;
// silhouette: covered in exactly one; background: in neither. `All` is their union. `Ignored`
// labels a pixel of a region the user left out (ImagePair::ignore): it is in no mask, All
// included, and forEachMaskRun skips it.
enum class Mask : std::uint8_t { Interior, Silhouette, Background, All, Ignored };
inline constexpr std::array<Mask, 4> kMasks = {Mask::All, Mask::Interior, Mask::Silhouette, Mask::Background};
inline constexpr scene::EnumNames<Mask, 4> kMaskNames{{{Mask::All, "all"},
                                                       {Mask::Interior, "interior"},
                                                       {Mask::Silhouette, "silhouette"},
                                                       {Mask::Background, "background"}}};
inline const char* maskName(Mask mask) { return scene::nameOf(kMaskNames, mask); }

// Colour channels and luminance Y = 0.2126 R + 0.7152 G + 0.0722 B (ITU-R BT.709, linear light).
enum class Channel : std::uint8_t { R, G, B, Y };
inline constexpr int kChannels = 4;
inline constexpr scene::EnumNames<Channel, 4> kChannelNames{
    {{Channel::R, "r"}, {Channel::G, "g"}, {Channel::B, "b"}, {Channel::Y, "y"}}};
inline const char* channelName(Channel channel) { return scene::nameOf(kChannelNames, channel); }

// Calls run(x0, x1, mask) for each maximal run [x0, x1) of one mask in a row of n pixels: a row
// of an object on a background has a handful, and each is processed with no per-pixel branch.
// The end of a run is found eight masks at a time (the first byte that differs from the run's).
static_assert(std::endian::native == std::endian::little, "forEachMaskRun reads masks as little-endian words");
template <class Run>
void forEachMaskRun(const Mask* row, int n, Run run) {
  VALO_DCHECK(n >= 0, "a row has no negative length");
  for (int x0 = 0; x0 < n;) {
    const Mask mask = row[x0];
    const std::uint64_t repeated = 0x0101010101010101ull * std::uint8_t(mask);
    int x1 = x0 + 1;
    for (; x1 + 8 <= n; x1 += 8) {
      std::uint64_t word;
      std::memcpy(&word, row + x1, sizeof word);
      if (const std::uint64_t differs = word ^ repeated) {
        // Little-endian: the lowest set byte is the first pixel of another mask.
        x1 += std::countr_zero(differs) / 8;
        break;
      }
    }
    if (x1 + 8 > n)
      while (x1 < n && row[x1] == mask) ++x1;
    if (mask != Mask::Ignored) run(x0, x1, mask);
    x0 = x1;
  }
}

// How an input stores its values: Display images (8/16-bit sRGB files such as PNG) are decoded
// to linear light for every metric and use LDR-FLIP; Linear images (EXR, HDR, float TIFF) are
// HDR data and use HDR-FLIP.
enum class Encoding : std::uint8_t { Linear, Display };

struct ComparedImage {
  scene::Image image;  // as read (display images keep their encoded values)
  Encoding encoding = Encoding::Linear;
  std::string label;  // file name or caller's name, for messages and the JSON
};

// Reads an image file (scene::readImage): files that declare sRGB (8- and 16-bit PNG, TIFF, ...)
// are display images, float files linear. Throws scene::InputError for an unreadable file.
// A file of more than `maxPixels` pixels (0: no limit) is an InputError, found before reading.
ComparedImage loadComparedImage(const std::filesystem::path& file, std::size_t maxPixels = 0);
// Both files of a comparison, read at the same time (decoding a compressed 1080p EXR takes about
// as long as every metric but FLIP). Where both are unreadable, the reference's error is thrown.
std::pair<ComparedImage, ComparedImage> loadComparedImages(const std::filesystem::path& reference,
                                                           const std::filesystem::path& test,
                                                           std::size_t maxPixels = 0);

class ImagePair {
 public:
  // Throws scene::InputError when the sizes differ, or the images do not both hold colour
  // (R, G, B) or both hold grey (one channel, replicated).
  ImagePair(const ComparedImage& reference, const ComparedImage& test);

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t pixels() const { return std::size_t(width_) * height_; }
  // Plane of channel c (linear light) of the reference (`test` false) or the test image.
  const float* plane(bool test, Channel c) const {
    VALO_DCHECK(int(c) < kChannels, "a compared channel is R, G, B or Y");
    return planes_.data() + (std::size_t(test) * kChannels + int(c)) * stride_;
  }
  // Mask of each pixel: Interior, Silhouette, Background, or Ignored.
  const Mask* masks() const { return masks_.data(); }
  // Leaves out of every mask the pixels where `ignored` is non-zero (one byte a pixel).
  void ignore(const std::vector<std::uint8_t>& ignored);
  std::size_t ignoredPixels() const { return ignoredPixels_; }
  // Whether the reference covers pixel p (A > 0; everywhere without a coverage channel).
  bool referenceCovers(std::size_t p) const { return referenceCovers_[p] != 0; }
  // Whether each image had a coverage channel A (an image without one counts as covered).
  bool coverage(bool test) const { return coverage_[test]; }
  // No NaN or Inf in any compared value of either image.
  bool finite() const { return finite_; }
  // Both inputs display-encoded: FLIP compares them as LDR images.
  bool display() const { return display_; }

 private:
  int width_ = 0, height_ = 0;
  // [image][channel][pixel], each plane starting 1088 bytes further into a 4 KiB page than the
  // last: planes an exact multiple of the page size apart would fight over the same cache sets.
  std::size_t stride_ = 0;
  scene::BigArray<float> planes_;
  scene::BigArray<Mask> masks_;
  scene::BigArray<std::uint8_t> referenceCovers_;
  std::array<bool, 2> coverage_{};
  bool display_ = false;
  bool finite_ = true;
  std::size_t ignoredPixels_ = 0;
};

}  // namespace valo::compare
