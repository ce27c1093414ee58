// The reference's performance targets (docs/reference.md), at 1920x1080, one directional light,
// Blinn-Phong: a 1M-triangle UV sphere under --surface phong, the analytic sphere under exact, the
// hit stage alone, and the naive baseline (one rtcIntersect1 per pixel on one thread).
// Run: build/release/bench/valo_reference_bench --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include "bench/sphere_scene.hpp"

#include "reference/reference.hpp"

namespace {

using namespace valo;

// A unit sphere filling the middle of the frame.
scene::Scene sphereScene(int segments) { return bench::sphereScene(segments, 4.0); }

constexpr int kMillion = 1000;  // 1000 x 500 segments: 998,000 triangles

void frame(benchmark::State& state, reference::Surface surface) {
  reference::ReferenceOptions options;
  options.surface = surface;
  const reference::Reference ref(sphereScene(kMillion), options);
  reference::ReferenceResult r = ref.render();
  for (auto _ : state) {
    r = ref.render(std::move(r.image));
    benchmark::DoNotOptimize(r.image.pixels().data());
  }
  state.counters["build_ms"] = r.stats.buildMs;
  state.counters["hit_ms"] = r.stats.hitMs;
  state.counters["shade_ms"] = r.stats.shadeMs;
  state.counters["rays"] = double(r.stats.rays);
}

void BM_FramePhongMillionTriangles(benchmark::State& state) { frame(state, reference::Surface::Phong); }
void BM_FrameExactSphere(benchmark::State& state) { frame(state, reference::Surface::Exact); }

void hitStage(benchmark::State& state, bool naive) {
  reference::ReferenceOptions options;
  options.surface = reference::Surface::Phong;
  options.packets = !naive;
  options.threads = naive ? 1 : 0;
  const reference::Reference ref(sphereScene(kMillion), options);
  for (auto _ : state) benchmark::DoNotOptimize(ref.trace());
  state.counters["Mrays/s"] =
      benchmark::Counter(double(ref.rayCount()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_HitStagePackets(benchmark::State& state) { hitStage(state, false); }
void BM_HitStageNaiveSingleThread(benchmark::State& state) { hitStage(state, true); }

void BM_BvhBuildMillionTriangles(benchmark::State& state) {
  reference::ReferenceOptions options;
  options.surface = reference::Surface::Phong;
  const scene::Scene s = sphereScene(kMillion);
  for (auto _ : state) benchmark::DoNotOptimize(reference::Reference(s, options).rayCount());
}

BENCHMARK(BM_FramePhongMillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_FrameExactSphere)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_HitStagePackets)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_HitStageNaiveSingleThread)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BvhBuildMillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
