#include "app/cli.hpp"

#include <exception>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::app {
namespace {

// "PATH: cannot create directories: Not a directory" from the library's
// "filesystem error: cannot create directories: Not a directory [PATH]".
std::string describe(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  if (what.starts_with("filesystem error: ")) what.erase(0, 18);
  if (const auto bracket = what.find(" ["); bracket != std::string::npos) what.erase(bracket);
  const std::string path = e.path1().empty() ? "" : e.path1().string() + ": ";
  const std::string other = e.path2().empty() ? "" : " (and " + e.path2().string() + ")";
  return path + what + other;
}

// A count of at least 1; CLI::PositiveNumber would print double's whole range when it fails.
const CLI::Validator kCount(
    [](std::string& text) -> std::string {
      if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos && text.find_first_not_of('0') != std::string::npos)
        return "";
      return "must be a whole number of at least 1 (got \"" + text + "\")";
    },
    "COUNT");

}  // namespace

int run(int argc, char** argv) {
  scene::removeTemporariesOnSignal();  // ^C or a cancelled CI job leaves no .tmp files
  CLI::App app{"valo: reference-vs-realtime lighting validation"};
  app.set_version_flag("--version", std::string("valo ") + VALO_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // global options may follow the subcommand
  GlobalOptions globals;
  app.add_option("--data-path", globals.dataPath,
                 "Extra folders (colon-separated) where mesh paths are looked for, before VALO_DATA_PATH");
  app.add_option("--max-pixels", globals.maxPixels, "Largest image, in pixels, valo renders or reads (default 64Mi)")
      ->check(kCount);
  app.add_option("--max-triangles", globals.maxTriangles, "Most triangles one frame may draw (default 100M)")->check(kCount);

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
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave (an output under a file, a read-only or full disk) is bad input.
    fmt::print(stderr, "valo: {}\n", describe(e));
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "valo: internal error: {}\n", e.what());
    return kInternalError;
  }
}

}  // namespace valo::app
