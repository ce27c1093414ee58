#include "scene/image_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/exr_reader.hpp"
#include "scene/frame_channels.hpp"
#include "scene/oiio_module.hpp"

namespace valo::scene {
namespace {

void writeWith(const std::filesystem::path& file, const char* format, const oiio::ImageHeader& header,
               const void* pixels) {
  const oiio::Functions& oiio = oiio::functions();
  writeAtomically(file, [&](const std::filesystem::path& temporary) {
    if (const std::string error = oiio.write(temporary.c_str(), format, header, pixels); !error.empty())
      throw InputError(fmt::format("{}: cannot write: {}", file.string(), error));
  });
}

oiio::ImageHeader headerOf(const Image& image) {
  oiio::ImageHeader header;
  header.width = image.width();
  header.height = image.height();
  header.channels = image.channels();
  return header;
}

// What the image libraries print on stderr while an image is read (libpng's default error and
// warning handlers print there, besides the error OpenImageIO returns), kept for valo's one line
// instead. stderr is the process's: captures are serialized (EXRs, read by valo's own reader,
// do not take this path).
class StderrCapture {
 public:
  StderrCapture() : lock_(mutex()) {
    std::fflush(stderr);
    file_ = std::tmpfile();
    saved_ = file_ ? ::dup(STDERR_FILENO) : -1;
    if (saved_ >= 0) ::dup2(::fileno(file_), STDERR_FILENO);
  }
  ~StderrCapture() { restore(); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // The distinct lines printed, joined by "; " (and stderr given back).
  std::string text() {
    restore();
    std::string all;
    if (file_) {
      std::rewind(file_);
      std::array<char, 4096> buffer;
      for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), file_)) > 0;) all.append(buffer.data(), n);
    }
    std::vector<std::string> lines;
    for (std::size_t begin = 0; begin < all.size();) {
      const std::size_t end = std::min(all.find('\n', begin), all.size());
      std::string line = all.substr(begin, end - begin);
      if (!line.empty() && std::find(lines.begin(), lines.end(), line) == lines.end()) lines.push_back(std::move(line));
      begin = end + 1;
    }
    return fmt::format("{}", fmt::join(lines, "; "));
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  void restore() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
  }

  std::lock_guard<std::mutex> lock_;
  std::FILE* file_ = nullptr;
  int saved_ = -1;
};

// OpenImageIO's error for `file`, with what its libraries printed.
std::string readError(const std::string& error, StderrCapture& capture) {
  const std::string printed = capture.text();
  return printed.empty() || error.find(printed) != std::string::npos ? error : fmt::format("{} ({})", error, printed);
}

}  // namespace

float srgbFromLinear(float x) { return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f; }

float linearFromSrgb(float x) { return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f); }

void writeExr(const Image& image, const std::filesystem::path& file) {
  oiio::ImageHeader header = headerOf(image);
  header.alphaChannel = image.channel(channelName(FrameChannel::A));
  header.zChannel = image.channel(channelName(FrameChannel::Z));
  // No write time in the header (OpenImageIO adds one unless told otherwise): the same image gives
  // the same file, byte for byte, so outputs can be compared and cached by content.
  header.strings = {{"compression", "zip"}, {"DateTime", ""}};
  for (const auto& [key, value] : image.metadata) header.strings.emplace_back(key, value);
  writeWith(file, "openexr", header, image.pixels().data());
}

void writePng(const Image& image, const std::filesystem::path& file, PngValues values) {
  const int r = image.channel("R"), g = image.channel("G"), b = image.channel("B");
  const std::array<int, 3> channels = {r, g, b};
  const int stride = image.channelCount();
  std::vector<unsigned char> rgb(std::size_t(image.width()) * image.height() * 3);
  tbb::parallel_for(0, image.height(), [&](int y) {
    const float* row = image.row(y);
    unsigned char* out = rgb.data() + std::size_t(y) * image.width() * 3;
    for (int c = 0; c < 3; ++c) {
      const int channel = channels[std::size_t(c)];
      for (int x = 0; x < image.width(); ++x) {
        float v = channel < 0 ? 0.0f : row[x * stride + channel];
        v = v >= 0.0f ? std::min(v, 1.0f) : 0.0f;  // NaN to 0
        if (values == PngValues::Linear) v = srgbFromLinear(v);
        out[x * 3 + c] = static_cast<unsigned char>(v * 255.0f + 0.5f);  // round to nearest (v ≥ 0)
      }
    }
  });
  oiio::ImageHeader header = headerOf(image);
  header.channels = {"R", "G", "B"};
  header.uint8 = true;
  header.strings = {{"oiio:ColorSpace", "sRGB"}};
  // zlib's fastest level with libpng's "sub" filter only: much faster to write than the defaults
  // (every filter tried per row, level 6), for somewhat larger files (docs/performance.md).
  header.ints = {{"png:compressionLevel", 1}, {"png:filter", 0x10 /* PNG_FILTER_SUB */}};
  writeWith(file, "png", header, rgb.data());
}

void checkPixelCount(const std::filesystem::path& file, int width, int height, std::size_t maxPixels) {
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  if (maxPixels > 0 && pixels > maxPixels)
    throw InputError(fmt::format("{}: {}x{} is {} pixels, more than --max-pixels {}", file.string(), width, height,
                                 pixels, maxPixels));
}

LoadedImage readImage(const std::filesystem::path& file, std::size_t maxPixels) {
  if (const std::string why = notAFile(file); !why.empty()) throw InputError(fmt::format("{}: {}", file.string(), why));
  if (isExrFile(file))
    if (std::optional<LoadedImage> exr = readScanlineExr(file, maxPixels)) return std::move(*exr);
  const oiio::Functions& oiio = oiio::functions();
  StderrCapture capture;
  oiio::ImageHeader header;
  std::string error;
  const std::unique_ptr<oiio::Reader, void (*)(oiio::Reader*)> in(oiio.open(file.c_str(), header, error), oiio.close);
  if (!in) throw InputError(fmt::format("{}: cannot read image: {}", file.string(), readError(error, capture)));
  if (header.depth > 1) throw InputError(fmt::format("{}: volume images are not supported", file.string()));
  checkPixelCount(file, header.width, header.height, maxPixels);
  // A file without channel names (rare; OpenImageIO names most) gets positional ones.
  for (std::size_t c = 0; c < header.channels.size(); ++c)
    if (header.channels[c].empty()) header.channels[c] = fmt::format("channel{}", c);
  LoadedImage loaded{Image(header.width, header.height, header.channels), header.colorSpace};
  if (error = oiio.read(in.get(), loaded.image.pixels().data()); !error.empty())
    throw InputError(fmt::format("{}: cannot read image: {}", file.string(), readError(error, capture)));
  for (auto& [key, value] : header.strings) loaded.image.metadata[key] = std::move(value);
  return loaded;
}

}  // namespace valo::scene
