// libvalo_oiio.so: valo's only calls into OpenImageIO (scene/oiio_module.hpp says why they are a
// module of their own). It links OpenImageIO and the C++ runtime, none of valo.

#include "scene/oiio_module.hpp"

#include <memory>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

namespace valo::scene::oiio {

struct Reader {
  std::unique_ptr<OIIO::ImageInput> input;
};

namespace {

OIIO::TypeDesc pixelType(const ImageHeader& header) {
  return header.uint8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
}

std::string write(const char* file, const char* format, const ImageHeader& header, const void* pixels) {
  OIIO::ImageSpec spec(header.width, header.height, int(header.channels.size()), pixelType(header));
  spec.channelnames = header.channels;
  spec.alpha_channel = header.alphaChannel;
  spec.z_channel = header.zChannel;
  for (const auto& [key, value] : header.strings) spec.attribute(key, value);
  for (const auto& [key, value] : header.ints) spec.attribute(key, value);
  auto out = OIIO::ImageOutput::create(format);
  if (!out) return OIIO::geterror();
  if (!out->open(file, spec) || !out->write_image(pixelType(header), pixels) || !out->close()) return out->geterror();
  return "";
}

Reader* open(const char* file, ImageHeader& header, std::string& error) {
  auto reader = std::make_unique<Reader>(Reader{OIIO::ImageInput::open(file)});
  if (!reader->input) {
    error = OIIO::geterror();
    return nullptr;
  }
  const OIIO::ImageSpec& spec = reader->input->spec();
  header.width = spec.width;
  header.height = spec.height;
  header.depth = spec.depth;
  header.channels = spec.channelnames;
  header.channels.resize(std::size_t(spec.nchannels));
  header.alphaChannel = spec.alpha_channel;
  header.zChannel = spec.z_channel;
  header.colorSpace = spec.get_string_attribute("oiio:ColorSpace");
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING) header.strings.emplace_back(p.name().string(), p.get_string());
  return reader.release();
}

std::string read(Reader* reader, float* pixels) {
  OIIO::ImageInput& in = *reader->input;
  if (!in.read_image(0, 0, 0, in.spec().nchannels, OIIO::TypeDesc::FLOAT, pixels)) return in.geterror();
  return "";
}

void close(Reader* reader) {
  reader->input->close();
  delete reader;
}

std::string colormap(const char* name, int samples, float* rgb) {
  OIIO::ImageBuf ramp(OIIO::ImageSpec(samples, 1, 1, OIIO::TypeDesc::FLOAT));
  for (int i = 0; i < samples; ++i) {
    const float v = samples > 1 ? float(i) / float(samples - 1) : 0.0f;
    ramp.setpixel(i, 0, &v);
  }
  const OIIO::ImageBuf mapped = OIIO::ImageBufAlgo::color_map(ramp, 0, name);
  if (mapped.has_error()) return mapped.geterror();
  for (int i = 0; i < samples; ++i) mapped.getpixel(i, 0, rgb + 3 * i, 3);
  return "";
}

std::string drawText(float* pixels, int width, int height, int channels, int x, int y, const char* text, int size,
                     const char* font, const float* colour, Align align) {
  // OpenImageIO 2.4's render_text asserts on text wholly outside the image.
  const OIIO::ROI box = OIIO::ImageBufAlgo::text_size(text, size, font);
  const int w = box.defined() ? box.width() : size * int(std::string_view(text).size());
  if (x + w < 0 || x - w >= width || y + 2 * size < 0 || y - size >= height) return "";
  OIIO::ImageBuf buffer(OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::FLOAT), pixels);  // in place
  const auto alignX = align == Align::Left     ? OIIO::ImageBufAlgo::TextAlignX::Left
                      : align == Align::Center ? OIIO::ImageBufAlgo::TextAlignX::Center
                                               : OIIO::ImageBufAlgo::TextAlignX::Right;
  const OIIO::cspan<float> c(colour, channels);
  if (!OIIO::ImageBufAlgo::render_text(buffer, x, y, text, size, font, c, alignX, OIIO::ImageBufAlgo::TextAlignY::Top))
    return buffer.geterror();
  return "";
}

constexpr Functions kFunctions = {kVersion, write, open, read, close, colormap, drawText};

}  // namespace
}  // namespace valo::scene::oiio

extern "C" __attribute__((visibility("default"))) const valo::scene::oiio::Functions* valo_oiio_functions(int version) {
  return version == valo::scene::oiio::kVersion ? &valo::scene::oiio::kFunctions : nullptr;
}
