// valo bench SCENE -o OUTDIR [--frames N] [--tessellations LIST] [--techniques LIST]
//            [--lighting LIST] [--backends LIST] [--size WxH] [--targets LIST]
// Time against error (app/studies/time_error_sweep.hpp); a progress bar on a terminal, one line
// per point otherwise.
#include <unistd.h>
#include <cstdio>

#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "app/progress_bar.hpp"
#include "app/realtime_backend.hpp"
#include "app/studies/time_error_sweep.hpp"
#include "scene/error.hpp"
#include "scene/scene_file.hpp"

namespace valo::app {
namespace {}  // namespace

Command addBench(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string scene, output, size;
    int frames = 5;
    std::vector<int> tessellations = {8, 16, 32, 64, 128, 256, 512, 1024};
    std::vector<std::string> techniques = {"flat", "gouraud", "phong"};
    std::vector<std::string> lighting = scene::allNames(scene::kLightingModelNames), backends;
    std::vector<double> targets = {3e-2, 1e-2, 3e-3, 1e-3};
  };
  auto o = std::make_shared<Options>();
  o->backends = builtBackends();
  CLI::App* sub =
      app.add_subcommand("bench", "Time against error over tessellation, technique, lighting model and backend");
  sub->add_option("scene", o->scene, "Scene file")->required();
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--frames", o->frames, "Timed frames per point (the median is kept)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  sub->add_option("--tessellations", o->tessellations, "Segments for analytic shapes")
      ->check(CLI::Range(3, 1 << 16))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--techniques", o->techniques, "flat,gouraud,phong")
      ->check(oneOf(realtime::kTechniqueNames))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--lighting", o->lighting, "phong,blinn-phong")
      ->check(oneOf(scene::kLightingModelNames))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--backends", o->backends, "soft,gl,vulkan")
      ->check(oneOf(kBackendNames))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--size", o->size, "Image size WxH (default: the camera's)");
  sub->add_option("--targets", o->targets, "Interior RMSE targets for the cheapest-configuration answers")
      ->check(positiveValidator())
      ->delimiter(',')
      ->capture_default_str();
  return {sub, [o, &globals] {
            const scene::Scene s = scene::loadScene(o->scene, scene::DataPath::fromEnvironment(globals.dataPath));
            const ImageSize size = parseSize(o->size);
            checkPixels(size, s.camera.width, s.camera.height, globals.maxPixels,
                        o->size.empty() ? o->scene : "--size " + o->size);
            for (int t : o->tessellations)
              checkTriangles(s, t, true, globals.maxTriangles, fmt::format("--tessellations {}", t));
            studies::SweepOptions options;
            options.tessellations = o->tessellations;
            options.techniques.clear();
            for (const std::string& t : o->techniques)
              options.techniques.push_back(named(realtime::kTechniqueNames, t));
            options.lighting.clear();
            for (const std::string& l : o->lighting) options.lighting.push_back(named(scene::kLightingModelNames, l));
            options.backends = o->backends;
            options.frames = o->frames;
            options.width = size.width, options.height = size.height;
            options.errorTargets = o->targets;
            if (isatty(fileno(stdout)))
              options.progress = progressBar;
            else
              options.progress = [](std::size_t done, std::size_t total, const std::string& line) {
                fmt::print("  [{}/{}] {}\n", done, total, line);
              };
            const studies::SweepReport r = studies::timeErrorSweep(s, options, o->output);
            for (const auto& [lighting, a] : r.analysis)
              for (const studies::TargetAnswer& t : a.targets)
                fmt::print("  {}: cheapest with interior RMSE <= {}: {}\n", lighting, t.target,
                           t.cheapest ? fmt::format("{} ({:.3f} ms)", r.points[*t.cheapest].id,
                                                    r.points[*t.cheapest].stages.frame)
                                      : "none");
            fmt::print("valo bench: {} points ({} could not run) in {}, {}, {}\n", r.points.size(), r.errors.size(),
                       (std::filesystem::path(o->output) / "bench.json").string(),
                       (std::filesystem::path(o->output) / "bench.csv").string(),
                       (std::filesystem::path(o->output) / "index.html").string());
            return int(kOk);
          }};
}

}  // namespace valo::app
