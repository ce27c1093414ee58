// compare/ on a 1920x1080 pair in memory: our normal case, one object on black. The reference
// is the ray-cast Phong surface of the benchmarks' sphere, the test its Gouraud rasterization.
#include <filesystem>
#include <system_error>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <benchmark/benchmark.h>
#include <unistd.h>

#include "bench/sphere_scene.hpp"
#include "compare/compare.hpp"
#include "compare/heatmap.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/image_io.hpp"

namespace valo::bench {
namespace {

// Built on first use: each benchmark takes it before its timing starts.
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
  const compare::ImagePair& p = pair();
  for (auto _ : state) benchmark::DoNotOptimize(compare::errorStats(p, {0.01}));
}
BENCHMARK(BM_ErrorStats)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Ssim(benchmark::State& state) {
  const compare::ImagePair& p = pair();
  for (auto _ : state) benchmark::DoNotOptimize(compare::meanSsim(p));
}
BENCHMARK(BM_Ssim)->Unit(benchmark::kMillisecond)->UseRealTime();

// Every metric but FLIP at 1920x1080: the headline figure of docs/compare.md, "Performance".
void BM_MetricsWithoutFlip(benchmark::State& state) {
  compare::CompareOptions o;
  o.flip = false;
  const compare::ImagePair& p = pair();
  compare::Comparison c;
  for (auto _ : state) benchmark::DoNotOptimize(c = compare::compareImages(p, o));
  state.counters["interior_px"] = double(c.metrics[int(compare::Mask::Interior)].pixels);
  state.counters["silhouette_px"] = double(c.metrics[int(compare::Mask::Silhouette)].pixels);
}
BENCHMARK(BM_MetricsWithoutFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LdrFlip(benchmark::State& state) {
  compare::FlipOptions o;
  o.mode = compare::FlipMode::Ldr;
  const compare::ImagePair& p = pair();
  for (auto _ : state) benchmark::DoNotOptimize(compare::flip(p, o));
}
BENCHMARK(BM_LdrFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_HdrFlip(benchmark::State& state) {
  compare::FlipOptions o;
  o.mode = compare::FlipMode::Hdr;
  const compare::ImagePair& p = pair();
  for (auto _ : state) {
    const compare::FlipResult r = compare::flip(p, o);
    state.counters["exposures"] = r.exposureCount;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_HdrFlip)->Unit(benchmark::kMillisecond)->UseRealTime();

// The reference as `valo reference` writes it (1080p float RGBA, ZIP), in a file of this process's
// own that is removed at exit.
const std::filesystem::path& referenceExr() {
  struct File {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("valo-bench-" + std::to_string(::getpid()) + ".exr");
    File() {
      const scene::Scene s = sphereScene(64, 2.8);
      reference::ReferenceOptions ro;
      ro.surface = reference::Surface::Phong;
      scene::writeExr(reference::Reference(s, ro).render().image, path);
    }
    ~File() {
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    }
  };
  static const File file;
  return file.path;
}

// valo's EXR reading (OpenEXR's core library, chunks on every core: scene/exr_reader.hpp) against
// OpenImageIO's reader on the same file, as idiff reads it.
void BM_ReadExr(benchmark::State& state) {
  const std::filesystem::path& file = referenceExr();
  for (auto _ : state) benchmark::DoNotOptimize(scene::readImage(file));
}
BENCHMARK(BM_ReadExr)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadExrOpenImageIO(benchmark::State& state) {
  const std::string file = referenceExr().string();
  std::vector<float> pixels;
  for (auto _ : state) {
    auto in = OIIO::ImageInput::open(file);
    const OIIO::ImageSpec& spec = in->spec();
    pixels.resize(std::size_t(spec.width) * spec.height * spec.nchannels);
    in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
    benchmark::DoNotOptimize(pixels.data());
  }
}
BENCHMARK(BM_ReadExrOpenImageIO)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Heatmap(benchmark::State& state) {
  const compare::ImagePair& p = pair();
  for (auto _ : state) benchmark::DoNotOptimize(compare::heatmap(p, {}));
}
BENCHMARK(BM_Heatmap)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace valo::bench
BENCHMARK_MAIN();
