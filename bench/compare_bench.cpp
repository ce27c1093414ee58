// compare/ on a 1920x1080 pair in memory: our normal case, one object on black. The reference
// is the ray-cast Phong surface of the benchmarks' sphere, the test its Gouraud rasterization.
#include <benchmark/benchmark.h>

#include "bench/sphere_scene.hpp"
#include "compare/compare.hpp"
#include "compare/heatmap.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"

namespace valo::bench {
namespace {

const compare::ImagePair& pair() {
  static const compare::ImagePair p = [] {
    const scene::Scene s = sphereScene(64, 2.8);
    reference::ReferenceOptions ro;
    ro.surface = reference::Surface::Phong;
    realtime::RasterOptions rs;
    rs.shading = realtime::Shading::Gouraud;
    return compare::ImagePair({reference::Reference(s, ro).render().image, compare::Encoding::Linear, "reference"},
                              {realtime::Rasterizer(s, rs).render().image, compare::Encoding::Linear, "gouraud"});
  }();
  return p;
}

void BM_ErrorStats(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(compare::errorStats(pair(), {0.01}));
}
BENCHMARK(BM_ErrorStats)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Ssim(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(compare::meanSsim(pair()));
}
BENCHMARK(BM_Ssim)->Unit(benchmark::kMillisecond)->UseRealTime();

// Every metric but FLIP: the 15 ms target.
void BM_MetricsWithoutFlip(benchmark::State& state) {
  compare::CompareOptions o;
  o.flip = false;
  for (auto _ : state) benchmark::DoNotOptimize(compare::compareImages(pair(), o));
}
BENCHMARK(BM_MetricsWithoutFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LdrFlip(benchmark::State& state) {
  compare::FlipOptions o;
  o.mode = compare::FlipMode::Ldr;
  for (auto _ : state) benchmark::DoNotOptimize(compare::flip(pair(), o));
}
BENCHMARK(BM_LdrFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HdrFlip(benchmark::State& state) {
  compare::FlipOptions o;
  o.mode = compare::FlipMode::Hdr;
  for (auto _ : state) {
    const compare::FlipResult r = compare::flip(pair(), o);
    state.counters["exposures"] = r.exposureCount;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_HdrFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Heatmap(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(compare::heatmap(pair(), {}));
}
BENCHMARK(BM_Heatmap)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace valo::bench
BENCHMARK_MAIN();
