#include "compare/image_pair.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "scene/error.hpp"
#include "scene/image_io.hpp"
#include "scene/isa.hpp"

namespace valo::compare {
namespace {

// The colour channels of `image`: R, G, B, or one grey channel three times; empty if neither.
std::array<int, 3> colourChannels(const scene::Image& image) {
  const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B");
  if (r >= 0 && g >= 0 && b >= 0) return {r, g, b};
  if (image.channelCount() - (image.channel("A") >= 0 ? 1 : 0) == 1) {
    const int grey = image.channels()[0] == "A" ? 1 : 0;
    return {grey, grey, grey};
  }
  return {-1, -1, -1};
}

// sRGB decoding of 8-bit values goes through a table (the files' values are exactly k/255).
float decode(float encoded, const std::array<float, 256>& table) {
  const float k = std::nearbyint(encoded * 255.0f);
  if (k >= 0.0f && k <= 255.0f && encoded == k / 255.0f) return table[std::size_t(k)];
  return scene::linearFromSrgb(encoded);
}

}  // namespace

ComparedImage loadComparedImage(const std::filesystem::path& file, std::size_t maxPixels) {
  scene::LoadedImage loaded = scene::readImage(file, maxPixels);
  const bool display = loaded.encoding == "sRGB" || loaded.encoding == "srgb";  // OpenImageIO's oiio:ColorSpace
  return {std::move(loaded.image), display ? Encoding::Display : Encoding::Linear, file.string()};
}

std::pair<ComparedImage, ComparedImage> loadComparedImages(const std::filesystem::path& reference,
                                                           const std::filesystem::path& test, std::size_t maxPixels) {
  std::pair<ComparedImage, ComparedImage> images;
  std::exception_ptr failed[2];
  auto load = [&](int i, const std::filesystem::path& file, ComparedImage& out) {
    try {
      out = loadComparedImage(file, maxPixels);
    } catch (...) {
      failed[i] = std::current_exception();
    }
  };
  tbb::parallel_invoke([&] { load(0, reference, images.first); }, [&] { load(1, test, images.second); });
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  return images;
}

ImagePair::ImagePair(const ComparedImage& reference, const ComparedImage& test)
    : width_(reference.image.width()),
      height_(reference.image.height()),
      display_(reference.encoding == Encoding::Display && test.encoding == Encoding::Display) {
  const scene::Image& ref = reference.image;
  const scene::Image& tst = test.image;
  if (ref.width() != tst.width() || ref.height() != tst.height())
    throw scene::InputError(fmt::format("{}: size {}x{} differs from the reference {} ({}x{})", test.label, tst.width(),
                                        tst.height(), reference.label, ref.width(), ref.height()));
  const std::array<std::array<int, 3>, 2> colour = {colourChannels(ref), colourChannels(tst)};
  for (int i = 0; i < 2; ++i)
    if (colour[i][0] < 0)
      throw scene::InputError(
          fmt::format("{}: no colour channels (needs R, G, B or a single grey channel)", (i ? test : reference).label));
  if ((colour[0][0] == colour[0][1]) != (colour[1][0] == colour[1][1]))
    throw scene::InputError(fmt::format("{}: channel set ({}) differs from the reference {} ({})", test.label,
                                        fmt::join(tst.channels(), ","), reference.label,
                                        fmt::join(ref.channels(), ",")));

  std::array<float, 256> table;
  for (int k = 0; k < 256; ++k) table[k] = scene::linearFromSrgb(float(k) / 255.0f);
  const std::array<int, 2> alpha = {ref.channel("A"), tst.channel("A")};
  coverage_ = {alpha[0] >= 0, alpha[1] >= 0};
  stride_ = (pixels() + 1023) / 1024 * 1024 + 272;
  planes_ = scene::BigArray<float>(2 * kChannels * stride_);
  masks_ = scene::BigArray<Mask>(pixels());
  referenceCovers_ = scene::BigArray<std::uint8_t>(pixels());

  std::vector<char> rowFinite(std::size_t(height_), 1);
  const auto scanRow = [&](int y) {
    for (int i = 0; i < 2; ++i) {
      const scene::Image& image = i ? tst : ref;
      const bool display = (i ? test : reference).encoding == Encoding::Display;
      const float* row = image.row(y);
      const int stride = image.channelCount();
      for (int x = 0; x < width_; ++x) {
        const std::size_t p = std::size_t(y) * width_ + x;
        float rgb[3];
        for (int c = 0; c < 3; ++c) {
          const float v = row[x * stride + colour[i][c]];
          rgb[c] = display ? decode(v, table) : v;
          planes_[(std::size_t(i) * kChannels + c) * stride_ + p] = rgb[c];
        }
        const float lum = 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
        planes_[(std::size_t(i) * kChannels + int(Channel::Y)) * stride_ + p] = lum;
        if (!(std::isfinite(rgb[0]) && std::isfinite(rgb[1]) && std::isfinite(rgb[2]) && std::isfinite(lum)))
          rowFinite[std::size_t(y)] = 0;
      }
    }
    for (int x = 0; x < width_; ++x) {
      const std::size_t p = std::size_t(y) * width_ + x;
      // Coverage is A > 0 (docs/conventions.md, "Images": A is 1 where a surface was hit, fractional where partly).
      // A non-finite A is a non-finite pixel: covered, and NaN in every plane, so that it
      // counts in nonfinite_pixels and fails the gates instead of leaving the interior.
      const auto covers = [&](int i) {
        if (alpha[i] < 0) return true;
        const float value = (i ? tst : ref).at(x, y, alpha[i]);
        if (std::isfinite(value)) return value > 0.0f;
        for (int c = 0; c < kChannels; ++c)
          planes_[(std::size_t(i) * kChannels + c) * stride_ + p] = std::numeric_limits<float>::quiet_NaN();
        rowFinite[std::size_t(y)] = 0;
        return true;
      };
      const bool a = covers(0), b = covers(1);
      referenceCovers_[p] = a;
      masks_[p] = a && b ? Mask::Interior : a || b ? Mask::Silhouette : Mask::Background;
    }
  };
  tbb::parallel_for(0, height_, scene::atIsa(scene::kernelIsa(), scanRow));
  finite_ = std::all_of(rowFinite.begin(), rowFinite.end(), [](char f) { return f != 0; });
}

void ImagePair::ignore(const std::vector<std::uint8_t>& ignored) {
  if (ignored.size() != pixels())
    throw std::invalid_argument(fmt::format("ImagePair::ignore: {} bytes for {} pixels", ignored.size(), pixels()));
  for (std::size_t p = 0; p < pixels(); ++p)
    if (ignored[p] && masks_[p] != Mask::Ignored) masks_[p] = Mask::Ignored, ++ignoredPixels_;
}

}  // namespace valo::compare
