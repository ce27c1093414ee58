// valo demo: the README's first command. Runs the default suite (data/suites/default.json: the
// thesis' sphere under every technique, lighting model and a range of tessellations, and the
// other data/ scenes) into out/, and says where the report is.
#include <filesystem>

#include <fmt/format.h>

#include "app/cli.hpp"
#include "scene/error.hpp"

namespace valo::app {

Command addDemo(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string data;
    std::string output = "out";
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("demo", "The default suite on data/, into out/");
  sub->add_option("--data", o->data, "The data folder (default: ./data, else the source tree's)");
  sub->add_option("-o,--output", o->output, "Output folder")->capture_default_str();
  return {sub, [o, &globals] {
            namespace fs = std::filesystem;
            fs::path data = o->data;
            if (data.empty())
              data = fs::is_regular_file("data/suites/default.json") ? fs::path("data")
                                                                     : fs::path(VALO_SOURCE_DIR) / "data";
            const fs::path file = data / "suites" / "default.json";
            if (!fs::is_regular_file(file))
              throw scene::InputError(fmt::format("{}: no such suite file", file.string()));
            fmt::print("valo demo: running {} into {}\n", file.string(), o->output);
            suite::RunOptions options;
            options.output = o->output;
            options.maxPixels = globals.maxPixels;
            options.maxTriangles = globals.maxTriangles;
            options.progress = suiteProgress();
            return runSuiteFile(file.string(), options, globals, "demo");
          }};
}

}  // namespace valo::app
