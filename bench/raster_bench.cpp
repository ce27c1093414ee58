// The software rasterizer's performance targets (docs/realtime.md): 1920x1080, RGBA32F colour and
// 32-bit depth, one directional light, Blinn-Phong, a UV sphere filling about a third of the frame
// at 10k, 100k and 1M triangles, for each technique.
// Run: build/release/bench/valo_raster_bench --benchmark_repetitions=3 --benchmark_min_time=20x
#include <benchmark/benchmark.h>

#include "bench/sphere_scene.hpp"

#include <algorithm>
#include <chrono>
#include <vector>

#include "realtime/rasterizer.hpp"
#ifdef VALO_HAS_GL
#include "realtime/gl/gl_rasterizer.hpp"
#endif

namespace {

using namespace valo;

// A unit sphere covering about a third of the frame.
scene::Scene sphereScene(int segments) { return bench::sphereScene(segments, 4.3); }

void frame(benchmark::State& state, realtime::Shading shading) {
  realtime::RasterOptions options;
  options.shading = shading;
  const realtime::Rasterizer raster(sphereScene(int(state.range(0))), options);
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
}

void BM_Phong(benchmark::State& state) { frame(state, realtime::Shading::Phong); }
void BM_Gouraud(benchmark::State& state) { frame(state, realtime::Shading::Gouraud); }
void BM_Flat(benchmark::State& state) { frame(state, realtime::Shading::Flat); }

// Segments for about 10k, 100k and 1M triangles (2 s (s/2 - 1)).
#define VALO_SIZES ->Arg(100)->Arg(317)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0)
BENCHMARK(BM_Phong) VALO_SIZES;
BENCHMARK(BM_Gouraud) VALO_SIZES;
BENCHMARK(BM_Flat) VALO_SIZES;

#ifdef VALO_HAS_GL
// The software rasterizer against the OpenGL backend (Mesa's llvmpipe without a GPU) on the
// identical scene, in the same run: the medians of each and their ratios (below 1: the software
// rasterizer is faster), against the GL frame with its readback and against its draws alone.
void BM_SoftOverGl(benchmark::State& state) {
  realtime::RasterOptions options;
  options.shading = realtime::Shading::Phong;
  const scene::Scene s = sphereScene(int(state.range(0)));
  const realtime::Rasterizer soft(s, options);
  const realtime::gl::GlRasterizer gl(s, options);
  gl.render();  // the first frame compiles the driver's shaders
  std::vector<double> softMs, glMs, glDrawMs;
  realtime::RasterResult r;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    r = soft.render(std::move(r.image));
    auto t1 = std::chrono::steady_clock::now();
    const realtime::RasterResult g = gl.render();
    auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(g.image.pixels().data());
    softMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    glMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    glDrawMs.push_back(g.stats.rasterMs);
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  state.counters["soft_ms"] = median(softMs);
  state.counters["gl_ms"] = median(glMs);
  state.counters["gl_draw_ms"] = median(glDrawMs);  // draws to glFinish, without the readback
  state.counters["soft/gl"] = median(softMs) / median(glMs);
  state.counters["soft/gl_draw"] = median(softMs) / median(glDrawMs);
}
BENCHMARK(BM_SoftOverGl)->Arg(100)->Arg(317)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(20);
#endif

}  // namespace

BENCHMARK_MAIN();
