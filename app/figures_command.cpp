// valo figures -o OUTDIR [--data DIR]: the thesis' figures and its claims, measured
// (app/studies/thesis_figures.hpp). Exit 1 when a claim does not hold.
#include <filesystem>

#include <fmt/format.h>

#include "app/cli.hpp"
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
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub =
      app.add_subcommand("figures", "Regenerate the thesis' figures with error maps, and measure its claims");
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--data", o->data, "The data folder (default: ./data, else the source tree's)");
  return {sub, [o, &globals] {
            const auto data = defaultDataDir(o->data);
            const studies::ThesisFigures r =
                studies::thesisFigures(data, scene::DataPath::fromEnvironment(globals.dataPath), o->output);
            for (const studies::Claim& c : r.claims) fmt::print("  {:<5} {}\n", c.holds ? "holds" : "FAILS", c.claim);
            fmt::print("valo figures: {} figures and the numbers in {}\n", r.figures.size(),
                       (std::filesystem::path(o->output) / "figures.md").string());
            return r.allHold() ? int(kOk) : int(kGateFailed);
          }};
}

}  // namespace valo::app
