// Determinism: every data/ scene rendered twice, and with one and with two threads, gives
// bit-identical EXR files, from the reference and from the software rasterizer; and frames drawn
// from two threads at once are the frame drawn alone.
#include <array>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/raycast_agreement.hpp"
#include "tests/scratch.hpp"

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

// The EXR file of `image`, as bytes.
std::string bytes(const scene::Image& image, const std::string& name) {
  const fs::path file = test::scratchPath("determinism-" + name + ".exr");
  scene::writeExr(image, file);
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

scene::Scene dataScene(const std::string& file) {
  return scene::loadScene(fs::path(VALO_DATA_DIR) / "scenes" / file, scene::DataPath({VALO_SHARED_MESHES}));
}

class DeterministicFrames : public ::testing::TestWithParam<std::string> {};

TEST_P(DeterministicFrames, ReferenceIsBitIdenticalAcrossRunsAndThreadCounts) {
  const scene::Scene s = dataScene(GetParam());
  for (const reference::Surface surface : {reference::Surface::Exact, reference::Surface::Phong}) {
    std::vector<std::string> runs;
    for (const int threads : {1, 2, 2}) {
      reference::ReferenceOptions o;
      o.surface = surface;
      o.width = 240, o.height = 135;
      o.aov = true;
      o.threads = threads;
      runs.push_back(bytes(reference::Reference(s, o).render().image, "reference"));
    }
    EXPECT_EQ(runs[0], runs[1]) << GetParam() << ": 1 and 2 threads differ";
    EXPECT_EQ(runs[1], runs[2]) << GetParam() << ": two runs differ";
  }
}

TEST_P(DeterministicFrames, RasterizerIsBitIdenticalAcrossRunsAndThreadCounts) {
  const scene::Scene s = dataScene(GetParam());
  for (const Shading shading :
       {Shading::Flat, Shading::Gouraud, Shading::Phong, Shading::Unlit, Shading::Wireframe, Shading::Scene}) {
    std::vector<std::string> runs;
    for (const int threads : {1, 2, 2}) {
      RasterOptions o;
      o.shading = shading;
      o.width = 240, o.height = 135;
      o.aov = true;
      o.threads = threads;
      runs.push_back(bytes(Rasterizer(s, o).render().image, "raster"));
    }
    EXPECT_EQ(runs[0], runs[1]) << GetParam() << " " << shadingName(shading) << ": 1 and 2 threads differ";
    EXPECT_EQ(runs[1], runs[2]) << GetParam() << " " << shadingName(shading) << ": two runs differ";
  }
}

// render() is const and documented safe to call from several threads (rasterizer.hpp): frames
// drawn by two threads at once from one Rasterizer, or one Reference, are each the frame drawn
// alone. The rasterizer keeps per-frame storage between frames; unguarded, two frames at once
// overwrite each other's screen vertices and set-up chunks.
TEST(ConcurrentRender, TwoThreadsEachGetTheFrameDrawnAlone) {
  const scene::Scene s = dataScene("multi-object.json");
  RasterOptions ro;
  ro.shading = Shading::Phong, ro.width = 240, ro.height = 135, ro.aov = true;
  const Rasterizer rasterizer(s, ro);
  reference::ReferenceOptions fo;
  fo.surface = reference::Surface::Phong, fo.width = 160, fo.height = 90;
  const reference::Reference ref(s, fo);
  const scene::Image rasterAlone = rasterizer.render().image, referenceAlone = ref.render().image;
  constexpr int kFrames = 12;
  std::array<int, 2> rasterDiffer{}, referenceDiffer{};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kFrames; ++i) {
        rasterDiffer[t] += rasterizer.render().image.pixels() != rasterAlone.pixels();
        if (i % 4 == 0) referenceDiffer[t] += ref.render().image.pixels() != referenceAlone.pixels();
      }
    });
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(rasterDiffer[t], 0) << "thread " << t << ": raster frames unlike the frame drawn alone, of " << kFrames;
    EXPECT_EQ(referenceDiffer[t], 0) << "thread " << t << ": reference frames unlike the frame drawn alone";
  }
}

INSTANTIATE_TEST_SUITE_P(DataScenes, DeterministicFrames, ::testing::ValuesIn(kDataScenes),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param.substr(0, param.param.find('.'));
                           std::erase(name, '-');
                           return name;
                         });

}  // namespace
}  // namespace valo::realtime
