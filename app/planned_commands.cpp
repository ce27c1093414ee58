// Subcommands of DESIGN.md's command line that this version registers (so --help shows their
// options) but does not implement yet: choosing one prints so and exits 2.
#include <fmt/format.h>

#include "app/cli.hpp"

namespace valo::app {
namespace {

struct Planned {
  std::string file, output;
};

Command planned(CLI::App* sub) {
  return {sub, [sub] {
            fmt::print(stderr, "valo {}: not implemented in this version of valo\n", sub->get_name());
            return int(kBadInput);
          }};
}

}  // namespace

std::vector<Command> addPlannedCommands(CLI::App& app) {
  static Planned o;  // option storage outlives parsing
  std::vector<Command> commands;

  CLI::App* stress = app.add_subcommand("stress", "Run the numerical-stability catalogue");
  stress->add_option("-o,--output", o.output, "Output folder")->required();
  commands.push_back(planned(stress));

  return commands;
}

}  // namespace valo::app
