// valo figures -o OUTDIR [--data DIR] [--scene FILE]: the thesis' figures and its claims, measured
// (app/studies/thesis_figures.hpp). Exit 1 when a claim does not hold.
#include <filesystem>

#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "app/realtime_backend.hpp"
#include "app/studies/figures_sweep.hpp"
#include "app/studies/thesis_figures.hpp"
#include "scene/error.hpp"

namespace valo::app {

std::filesystem::path defaultDataDir(const std::string& option) {
  namespace fs = std::filesystem;
  if (!option.empty()) return option;
  return fs::is_directory("data/scenes") ? fs::path("data") : fs::path(VALO_SOURCE_DIR) / "data";
}

Command addFigures(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string output, data;
    studies::FiguresOptions figures;
    std::string size;
    std::vector<int> sweep;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub =
      app.add_subcommand("figures", "Regenerate the thesis' figures with error maps, and measure its claims");
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--data", o->data, "The data folder (default: ./data, else the source tree's)");
  sub->add_option("--backend", o->figures.backend, "What draws the realtime images: soft | gl | vulkan")
      ->check(oneOf(kBackendNames))
      ->capture_default_str();
  sub->add_option("--scene", o->figures.scene,
                  "Measure every claim on this scene instead of the thesis' spheres (docs/figures.md)")
      ->check(CLI::ExistingFile);
  CLI::Option* tessellation = sub->add_option("--tessellation", o->figures.tessellation,
                                              "Segments of every analytic shape (default: the scenes')")
                                  ->check(CLI::Range(3, 65536));
  sub->add_option("--sweep", o->sweep, "Run every claim at each of these tessellations and plot them against triangles")
      ->check(CLI::Range(3, 65536))
      ->delimiter(',')
      ->excludes(tessellation);
  sub->add_option("--size", o->size, "Image size WxH of every figure and claim (the field of view is kept)");
  sub->add_option("--rounds", o->figures.rounds, "Frames per technique in each cost claim's alternated runs")
      ->check(CLI::Range(3, 1000))
      ->capture_default_str();
  return {sub, [o, &globals] {
            const auto data = defaultDataDir(o->data);
            const ImageSize size = parseSize(o->size);
            o->figures.width = size.width, o->figures.height = size.height;
            const scene::DataPath dataPath = scene::DataPath::fromEnvironment(globals.dataPath);
            const auto print = [](const studies::ThesisFigures& r) {
              for (const studies::Claim& c : r.claims)
                fmt::print("  {:<5} {:<19} {}\n", c.holds ? "holds" : "FAILS",
                           scene::nameOf(studies::kVerdictNames, c.verdictOf()), c.claim);
            };
            if (!o->sweep.empty()) {
              const studies::FiguresSweep sweep =
                  studies::figuresSweep(data, dataPath, o->output, o->figures, o->sweep);
              for (std::size_t k = 0; k < sweep.runs.size(); ++k) {
                fmt::print("{} segments, {} triangles:\n", sweep.tessellations[k], sweep.runs[k].triangles);
                print(sweep.runs[k]);
              }
              fmt::print("valo figures: {} tessellations, the plots in {}\n", sweep.runs.size(),
                         (std::filesystem::path(o->output) / "sweep.html").string());
              return sweep.allHold() ? int(kOk) : int(kGateFailed);
            }
            const studies::ThesisFigures r = studies::thesisFigures(data, dataPath, o->output, o->figures);
            print(r);
            fmt::print("valo figures: {} figures and the numbers in {}\n", r.figures.size(),
                       (std::filesystem::path(o->output) / "figures.md").string());
            return r.allHold() ? int(kOk) : int(kGateFailed);
          }};
}

}  // namespace valo::app
