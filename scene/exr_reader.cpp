#include "scene/exr_reader.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <OpenEXR/openexr.h>
#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "scene/error.hpp"

namespace valo::scene {
namespace {

// The library's messages, kept instead of printed (its default handler writes to stderr); chunks
// decode on several threads at once. The first message is the one reported.
struct Messages {
  std::mutex mutex;
  std::string first;
};

void keepMessage(exr_const_context_t context, exr_result_t code, const char* message) {
  void* data = nullptr;
  exr_get_user_data(context, &data);
  auto& messages = *static_cast<Messages*>(data);
  const std::lock_guard lock(messages.mutex);
  if (messages.first.empty()) messages.first = message ? message : exr_get_default_error_message(code);
}

class Context {
 public:
  explicit Context(const std::filesystem::path& file) : file_(file) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = keepMessage;
    init.user_data = &messages_;
    check(exr_start_read(&context_, file.c_str(), &init));
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context() { exr_finish(&context_); }

  exr_const_context_t get() const { return context_; }
  void check(exr_result_t result) {
    if (result == EXR_ERR_SUCCESS) return;
    const std::lock_guard lock(messages_.mutex);
    throw InputError(fmt::format("{}: cannot read image: {}", file_.string(),
                                 messages_.first.empty() ? exr_get_default_error_message(result) : messages_.first));
  }

 private:
  std::filesystem::path file_;
  Messages messages_;
  exr_context_t context_ = nullptr;
};

// One thread's decoder: the pipeline (its buffers reused from chunk to chunk) and the chunk's
// channels, decoded planar (the library's interleaving fast paths for four half channels ignore
// the channel pointers in OpenEXR 3.1, so interleaving is done here).
struct Decoder {
  exr_const_context_t context = nullptr;
  exr_decode_pipeline_t pipeline = EXR_DECODE_PIPELINE_INITIALIZER;
  bool started = false;
  std::vector<float> planes;
  Decoder() = default;
  Decoder(const Decoder&) = delete;
  Decoder& operator=(const Decoder&) = delete;
  ~Decoder() {
    if (started) exr_decoding_destroy(context, &pipeline);
  }
};

// Where each stored channel goes: R, G, B, A first, then the others in the file's order.
std::vector<int> channelOrder(const exr_attr_chlist_t& list, std::vector<std::string>& names) {
  const int n = list.num_channels;
  std::vector<int> target(std::size_t(n), -1);
  for (const char* first : {"R", "G", "B", "A"})
    for (int c = 0; c < n; ++c)
      if (std::string_view(list.entries[c].name.str, std::size_t(list.entries[c].name.length)) == first) {
        target[std::size_t(c)] = int(names.size());
        names.emplace_back(first);
      }
  for (int c = 0; c < n; ++c)
    if (target[std::size_t(c)] < 0) {
      target[std::size_t(c)] = int(names.size());
      names.emplace_back(list.entries[c].name.str, std::size_t(list.entries[c].name.length));
    }
  return target;
}

}  // namespace

bool isExrFile(const std::filesystem::path& file) {
  std::array<unsigned char, 4> magic{};
  std::ifstream in(file, std::ios::binary);
  in.read(reinterpret_cast<char*>(magic.data()), magic.size());
  return in && magic == std::array<unsigned char, 4>{0x76, 0x2f, 0x31, 0x01};
}

std::optional<LoadedImage> readScanlineExr(const std::filesystem::path& file, std::size_t maxPixels) {
  Context context(file);
  const exr_const_context_t ctx = context.get();
  int parts = 0;
  exr_storage_t storage{};
  context.check(exr_get_count(ctx, &parts));
  context.check(exr_get_storage(ctx, 0, &storage));
  if (parts != 1 || storage != EXR_STORAGE_SCANLINE) return std::nullopt;
  const exr_attr_chlist_t* list = nullptr;
  context.check(exr_get_channels(ctx, 0, &list));
  for (int c = 0; c < list->num_channels; ++c) {
    const exr_attr_chlist_entry_t& e = list->entries[c];
    if (e.x_sampling != 1 || e.y_sampling != 1 || e.pixel_type == EXR_PIXEL_UINT) return std::nullopt;
  }

  exr_attr_box2i_t window{};
  context.check(exr_get_data_window(ctx, 0, &window));
  const std::int64_t wide = std::int64_t(window.max.x) - window.min.x + 1,
                     high = std::int64_t(window.max.y) - window.min.y + 1;
  if (wide <= 0 || high <= 0 || wide > std::numeric_limits<int>::max() || high > std::numeric_limits<int>::max())
    throw InputError(
        fmt::format("{}: cannot read image: data window {}x{} is not a valid image size", file.string(), wide, high));
  const int w = int(wide), h = int(high);
  checkPixelCount(file, w, h, maxPixels);
  std::vector<std::string> names;
  const std::vector<int> target = channelOrder(*list, names);
  LoadedImage loaded{Image(w, h, names), "Linear"};
  Image& image = loaded.image;
  const int nc = image.channelCount();

  int chunks = 0, linesPerChunk = 0;
  context.check(exr_get_chunk_count(ctx, 0, &chunks));
  context.check(exr_get_scanlines_per_chunk(ctx, 0, &linesPerChunk));
  tbb::enumerable_thread_specific<Decoder> decoders;
  tbb::parallel_for(0, chunks, [&](int index) {
    Decoder& d = decoders.local();
    exr_chunk_info_t chunk{};
    context.check(exr_read_scanline_chunk_info(ctx, 0, window.min.y + index * linesPerChunk, &chunk));
    if (!d.started) {
      d.context = ctx;
      context.check(exr_decoding_initialize(ctx, 0, &chunk, &d.pipeline));
      d.started = true;
    } else {
      context.check(exr_decoding_update(ctx, 0, &chunk, &d.pipeline));
    }
    const int lines = chunk.height;
    const std::size_t plane = std::size_t(w) * std::size_t(lines);
    d.planes.resize(plane * std::size_t(nc));
    for (int c = 0; c < d.pipeline.channel_count; ++c) {
      exr_coding_channel_info_t& channel = d.pipeline.channels[c];
      channel.decode_to_ptr = reinterpret_cast<std::uint8_t*>(d.planes.data() + plane * std::size_t(c));
      channel.user_pixel_stride = sizeof(float);
      channel.user_line_stride = int(sizeof(float)) * w;
      channel.user_data_type = EXR_PIXEL_FLOAT;
      channel.user_bytes_per_element = sizeof(float);
    }
    context.check(exr_decoding_choose_default_routines(ctx, 0, &d.pipeline));
    context.check(exr_decoding_run(ctx, 0, &d.pipeline));
    for (int y = 0; y < lines; ++y) {
      float* row = image.row(chunk.start_y - window.min.y + y);
      for (int c = 0; c < nc; ++c) {
        const float* from = d.planes.data() + plane * std::size_t(c) + std::size_t(y) * std::size_t(w);
        float* to = row + target[std::size_t(c)];
        for (int x = 0; x < w; ++x) to[std::size_t(x) * std::size_t(nc)] = from[x];
      }
    }
  });

  int attributes = 0;
  context.check(exr_get_attribute_count(ctx, 0, &attributes));
  for (int i = 0; i < attributes; ++i) {
    const exr_attribute_t* a = nullptr;
    context.check(exr_get_attribute_by_index(ctx, 0, EXR_ATTR_LIST_FILE_ORDER, i, &a));
    if (a->type != EXR_ATTR_STRING || !a->string) continue;
    const std::string value(a->string->str, std::size_t(a->string->length));
    if (std::string_view(a->name) == "oiio:ColorSpace") loaded.encoding = value;
    image.metadata[a->name] = value;
  }
  return loaded;
}

}  // namespace valo::scene
