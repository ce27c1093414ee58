#include "app/cli.hpp"

#include <exception>

#include <fmt/format.h>

#include "scene/error.hpp"

namespace valo::app {

int run(int argc, char** argv) {
  CLI::App app{"valo: reference-vs-realtime lighting validation"};
  app.set_version_flag("--version", std::string("valo ") + VALO_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global options may follow the subcommand
  GlobalOptions globals;
  app.add_option("--data-path", globals.dataPath,
                 "Extra folders (colon-separated) where mesh paths are looked for, before VALO_DATA_PATH");
  app.add_option("--max-pixels", globals.maxPixels, "Largest image, in pixels, valo renders or reads (default 64Mi)")
      ->check(CLI::PositiveNumber);

  std::vector<Command> commands = {addSceneInfo(app, globals), addReference(app, globals), addRaster(app, globals), addCompare(app, globals),
                                   addSuite(app, globals),     addMerge(app, globals),     addFigures(app, globals),   addBench(app, globals),
                                   addStress(app, globals),    addDemo(app, globals)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    fmt::print(stderr, "valo: {} (see --help)\n", e.what());  // one line, as every bad input
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (c.parser->parsed()) return c.run();
    return kBadInput;
  } catch (const scene::InputError& e) {
    fmt::print(stderr, "valo: {}\n", e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "valo: internal error: {}\n", e.what());
    return kInternalError;
  }
}

}  // namespace valo::app
