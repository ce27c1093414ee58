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

  std::vector<Command> commands = {addSceneInfo(app, globals), addReference(app, globals), addRaster(app, globals), addCompare(app),
                                   addDemo(app, globals)};
  for (Command& c : addPlannedCommands(app)) commands.push_back(std::move(c));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, the version or the error
    return code == 0 ? kOk : kBadInput;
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
