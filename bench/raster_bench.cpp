// The software rasterizer's performance targets (docs/realtime.md): 1920x1080, RGBA32F colour and
// 32-bit depth, one directional light (or, for Phong and BM_Backends, a point light: the second
// argument, 0 or 1), Blinn-Phong, a UV sphere filling about a third of the frame at 10k, 100k and
// 1M triangles, for each technique.
// Run: build/release/bench/valo_raster_bench --benchmark_repetitions=3 --benchmark_min_time=20x
// Soft against the drivers in separate alternated runs: --benchmark_filter='BM_Phong|BM_GlPhong'
// --benchmark_enable_random_interleaving=true --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "bench/sphere_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "realtime/rasterizer.hpp"
#ifdef VALO_HAS_GL
#include "realtime/gl/gl_rasterizer.hpp"
#endif
#ifdef VALO_HAS_VULKAN
#include "realtime/vulkan/vulkan_rasterizer.hpp"
#endif

namespace {

using namespace valo;

// A unit sphere covering about a third of the frame.
scene::Scene sphereScene(int segments, std::int64_t point = 0) {
  return bench::sphereScene(segments, 4.3, point ? bench::BenchLight::Point : bench::BenchLight::Directional);
}

void frame(benchmark::State& state, realtime::Shading shading) {
  realtime::RasterOptions options;
  options.shading = shading;
  const realtime::Rasterizer raster(sphereScene(int(state.range(0)), state.range(1)), options);
  realtime::RasterResult r = raster.render();
  for (auto _ : state) {
    r = raster.render(std::move(r.image));
    benchmark::DoNotOptimize(r.image.pixels().data());
  }
  state.counters["triangles"] = double(r.stats.triangles);
  state.counters["vertex_ms"] = r.stats.vertexMs;
  state.counters["setup_ms"] = r.stats.setupMs;
  state.counters["raster_ms"] = r.stats.rasterMs;
  state.counters["shade_ms"] = r.stats.shadeMs;
  // The shade stage per covered pixel (alpha 1), on all the cores: it also writes the background.
  std::size_t covered = 0;
  for (int y = 0; y < r.image.height(); ++y)
    for (int x = 0; x < r.image.width(); ++x) covered += r.image.at(x, y, 3) > 0;
  state.counters["covered_px"] = double(covered);
  state.counters["shade_ns_per_px"] = r.stats.shadeMs * 1e6 / double(covered);
}

void BM_Phong(benchmark::State& state) { frame(state, realtime::Shading::Phong); }
void BM_Gouraud(benchmark::State& state) { frame(state, realtime::Shading::Gouraud); }
void BM_Flat(benchmark::State& state) { frame(state, realtime::Shading::Flat); }

// Segments for about 10k, 100k and 1M triangles (2 s (s/2 - 1)), and the light.
#define VALO_UNITS ->Unit(benchmark::kMillisecond)->UseRealTime()
#define VALO_SIZES ->ArgsProduct({{100, 317, 1000}, {0}}) VALO_UNITS->MinTime(1.0)
BENCHMARK(BM_Phong)->ArgsProduct({{100, 317, 1000}, {0, 1}}) VALO_UNITS->MinTime(1.0);
BENCHMARK(BM_Gouraud) VALO_SIZES;
BENCHMARK(BM_Flat) VALO_SIZES;

// The driver backends' Phong frame with its readback, each in a run of its own: with
// --benchmark_enable_random_interleaving=true and --benchmark_repetitions=N, Google Benchmark
// alternates these runs with BM_Phong's (the software rasterizer on the same scene), so the
// backends are compared in separate runs, in the same process, none slowing another's frames.
template <typename Renderer>
void driverPhong(benchmark::State& state) {
  realtime::RasterOptions options;
  options.shading = realtime::Shading::Phong;
  const Renderer renderer(sphereScene(int(state.range(0)), state.range(1)), options);
  realtime::RasterResult r = renderer.render();  // the first frame compiles the driver's shaders
  std::vector<double> drawMs;
  for (auto _ : state) {
    r = renderer.render();
    benchmark::DoNotOptimize(r.image.pixels().data());
    drawMs.push_back(r.stats.rasterMs);
  }
  std::sort(drawMs.begin(), drawMs.end());
  state.counters["draw_ms"] = drawMs[drawMs.size() / 2];  // to glFinish, or to the fence
}
#ifdef VALO_HAS_GL
void BM_GlPhong(benchmark::State& state) { driverPhong<realtime::gl::GlRasterizer>(state); }
BENCHMARK(BM_GlPhong)->ArgsProduct({{100, 317, 1000}, {0, 1}}) VALO_UNITS->MinTime(1.0);
#endif
#ifdef VALO_HAS_VULKAN
void BM_VulkanPhong(benchmark::State& state) { driverPhong<realtime::vulkan::VulkanRasterizer>(state); }
BENCHMARK(BM_VulkanPhong)->ArgsProduct({{100, 317, 1000}, {0, 1}}) VALO_UNITS->MinTime(1.0);
#endif

// Every backend built here on the identical scene, in the same run: the software rasterizer, the
// OpenGL backend (Mesa's llvmpipe without a GPU) and the Vulkan backend (lavapipe). Each round
// draws a block of frames of one backend, then of the next: interleaving single frames makes each
// slower. Reported: each backend's median frame with its readback (NAME_ms), its draws alone
// (NAME_draw_ms: to glFinish, or to the fence), and soft's ratio to each (below 1: soft is faster).
void BM_Backends(benchmark::State& state) {
  realtime::RasterOptions options;
  options.shading = realtime::Shading::Phong;
  const scene::Scene s = sphereScene(int(state.range(0)), state.range(1));
  struct Backend {
    std::string name;
    std::function<realtime::RasterResult()> frame;
    std::vector<double> ms, drawMs;
  };
  std::vector<Backend> backends;
  const realtime::Rasterizer soft(s, options);
  realtime::RasterResult softFrame;
  backends.push_back({"soft",
                      [&] {
                        softFrame = soft.render(std::move(softFrame.image));
                        return realtime::RasterResult{{}, softFrame.stats, {}};
                      },
                      {},
                      {}});
#ifdef VALO_HAS_GL
  const realtime::gl::GlRasterizer gl(s, options);
  backends.push_back({"gl", [&] { return gl.render(); }, {}, {}});
#endif
#ifdef VALO_HAS_VULKAN
  const realtime::vulkan::VulkanRasterizer vulkan(s, options);
  backends.push_back({"vulkan", [&] { return vulkan.render(); }, {}, {}});
#endif
  for (Backend& b : backends) b.frame();  // the first frame compiles the drivers' shaders
  constexpr int kBlock = 5;
  for (auto _ : state)
    for (Backend& b : backends)
      for (int k = 0; k < kBlock; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const realtime::RasterResult r = b.frame();
        const auto t1 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(r.image.pixels().data());
        b.ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        b.drawMs.push_back(b.name == "soft" ? b.ms.back() : r.stats.rasterMs);
      }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  for (const Backend& b : backends) {
    state.counters[b.name + "_ms"] = median(b.ms);
    if (b.name == "soft") continue;
    state.counters[b.name + "_draw_ms"] = median(b.drawMs);
    state.counters["soft/" + b.name] = median(backends.front().ms) / median(b.ms);
  }
}
BENCHMARK(BM_Backends)->ArgsProduct({{100, 317, 1000}, {0, 1}}) VALO_UNITS->Iterations(4);

}  // namespace

BENCHMARK_MAIN();
