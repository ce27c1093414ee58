#include "app/cli.hpp"

#include <charconv>
#include <cmath>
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

}  // namespace

CLI::Validator countValidator() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos &&
            text.find_first_not_of('0') != std::string::npos)
          return "";
        return "must be a whole number of at least 1 (got \"" + text + "\")";
      },
      "COUNT");
}

namespace {

// A finite number that `accept` accepts; else "must be NAME (got "TEXT")".
CLI::Validator numberValidator(bool (*accept)(double), const char* name) {
  return CLI::Validator(
      [accept, name](std::string& text) -> std::string {
        double x = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
        if (ec == std::errc() && end == text.data() + text.size() && std::isfinite(x) && accept(x)) return "";
        return std::string("must be ") + name + " (got \"" + text + "\")";
      },
      "X");
}

}  // namespace

CLI::Validator positiveValidator() {
  return numberValidator([](double x) { return x > 0; }, "a finite number > 0");
}

CLI::Validator nonNegativeValidator() {
  return numberValidator([](double x) { return x >= 0; }, "a finite number >= 0");
}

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
      ->check(countValidator());
  app.add_option("--max-triangles", globals.maxTriangles, "Most triangles one frame may draw (default 100M)")
      ->check(countValidator());

  std::vector<Command> commands = {addSceneInfo(app, globals), addReference(app, globals), addRaster(app, globals),
                                   addCompare(app, globals),   addSuite(app, globals),     addMerge(app, globals),
                                   addFigures(app, globals),   addBench(app, globals),     addStress(app, globals),
                                   addExport(app, globals),    addCache(app, globals),     addBaseline(app, globals),
                                   addDemo(app, globals)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);           // --help, --version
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
