// The same inputs give the same bytes at every instruction-set level (scene/isa.hpp): data/'s
// scenes rendered by the reference and by the software rasterizer, each technique and lighting
// model with its AOVs, and compared (metrics JSON, FLIP's error map, the heatmap), at each level
// this machine runs, byte for byte against the lowest level's. Shards of one suite run on mixed
// machines and baselines come from others: a difference here is a difference there.
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "compare/heatmap.hpp"
#include "compare/metrics.hpp"
#include "scene/isa.hpp"
#include "valo/valo.hpp"

namespace {

using valo::scene::Isa;

// What one level produced: named byte strings, with the shape of those that are images.
struct Item {
  std::string name, bytes;
  int width = 0;                      // 0: not an image
  std::vector<std::string> channels;  // per pixel, for an image
};
struct Output {
  std::vector<Item> items;
  void add(std::string name, const void* data, std::size_t size) {
    items.push_back({std::move(name), std::string(static_cast<const char*>(data), size), 0, {}});
  }
  void add(std::string name, const valo::scene::Image& image) {
    const std::size_t floats = std::size_t(image.width()) * image.height() * image.channelCount();
    add(std::move(name), image.row(0), floats * sizeof(float));
    items.back().width = image.width(), items.back().channels = image.channels();
  }
};

// Where two outputs' bytes first differ: "pixel (x, y) channel C: a vs b" for an image.
std::string firstDifference(const Item& a, const std::string& b) {
  if (a.bytes.size() != b.size()) return fmt::format("{} bytes vs {}", a.bytes.size(), b.size());
  std::size_t i = 0;
  while (i < b.size() && a.bytes[i] == b[i]) ++i;
  if (a.width == 0 || a.channels.empty()) return fmt::format("byte {}", i);
  const std::size_t value = i / sizeof(float), channels = a.channels.size(), pixel = value / channels;
  float x, y;
  std::memcpy(&x, a.bytes.data() + value * sizeof(float), sizeof x);
  std::memcpy(&y, b.data() + value * sizeof(float), sizeof y);
  return fmt::format("pixel ({}, {}) channel {}: {} vs {}", pixel % std::size_t(a.width), pixel / std::size_t(a.width),
                     a.channels[value % channels], x, y);
}

// A width that is no multiple of the rasterizer's spans (8 or 16 pixels, by level): rows end in a
// partial span and tiles in a partial one of 32 pixels.
constexpr int kWidth = 250, kHeight = 180;

Output render(const valo::scene::Scene& scene) {
  Output out;
  valo::ReferenceOptions ref;
  ref.width = kWidth, ref.height = kHeight, ref.aov = true;
  const valo::scene::Image exact = valo::renderReference(scene, ref);
  out.add("reference exact", exact);
  ref.surface = valo::reference::Surface::Phong;
  out.add("reference phong", valo::renderReference(scene, ref));
  for (const valo::Shading shading : {valo::Shading::Flat, valo::Shading::Gouraud, valo::Shading::Phong})
    for (const auto model : {valo::scene::LightingModel::Phong, valo::scene::LightingModel::BlinnPhong}) {
      valo::RasterOptions raster;
      raster.shading = shading, raster.lighting = model, raster.width = kWidth, raster.height = kHeight,
      raster.aov = true;
      const valo::scene::Image frame = valo::rasterize(scene, raster);
      const std::string name =
          fmt::format("soft {} {}", valo::realtime::shadingName(shading), valo::scene::lightingModelName(model));
      out.add(name, frame);
      // The comparison of the frame with the exact reference, through the library.
      const valo::compare::ComparedImage a{exact, valo::compare::Encoding::Linear, "reference"},
          b{frame, valo::compare::Encoding::Linear, "test"};
      const valo::compare::ImagePair pair(a, b);
      valo::CompareOptions options;
      options.thresholds = {1e-4, 1e-3, 0.01};
      const valo::CompareResult result = valo::compare::compareImages(pair, options);
      const std::string metrics = valo::compare::toJson(result.metrics).dump();
      out.add(name + " metrics", metrics.data(), metrics.size());
      if (result.flip)
        out.add(name + " flip map", result.flip->error.data(), result.flip->error.size() * sizeof(float));
      out.add(name + " heatmap", valo::compare::heatmap(pair, {}));
    }
  return out;
}

TEST(IsaIdentity, EveryLevelGivesTheSameBytes) {
  const std::vector<Isa> levels = valo::scene::runnableIsas();
  if (levels.size() < 2) GTEST_SKIP() << "one instruction-set level here: " << valo::scene::isaDescription(levels[0]);
  struct Reset {
    ~Reset() { valo::scene::setMaxIsa(std::nullopt); }
  } reset;
  for (const char* file : {"thesis-sphere.json", "mixed.json", "multi-object.json", "meshes.json"}) {
    const valo::scene::Scene scene = valo::loadScene(std::string(VALO_DATA_DIR) + "/scenes/" + file);
    valo::scene::setMaxIsa(levels.front());
    ASSERT_EQ(valo::scene::kernelIsa(), levels.front());
    const Output base = render(scene);
    for (std::size_t level = 1; level < levels.size(); ++level) {
      valo::scene::setMaxIsa(levels[level]);
      ASSERT_EQ(valo::scene::kernelIsa(), levels[level]);
      const Output other = render(scene);
      ASSERT_EQ(other.items.size(), base.items.size());
      for (std::size_t i = 0; i < base.items.size(); ++i) {
        const Item& expected = base.items[i];
        EXPECT_TRUE(other.items[i].bytes == expected.bytes)
            << file << ", " << expected.name << ": " << valo::scene::nameOf(valo::scene::kIsaNames, levels[level])
            << " differs from " << valo::scene::nameOf(valo::scene::kIsaNames, levels.front()) << " ("
            << expected.bytes.size() << " bytes; first at " << firstDifference(expected, other.items[i].bytes) << ")";
      }
    }
  }
}

}  // namespace
