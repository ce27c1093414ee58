// valo stress -o OUTDIR [--backends LIST] [--only CASE|CATEGORY] [--no-large]
// The numerical-stability catalogue (app/studies/stress_run.hpp, docs/stress.md): one line per
// case as it finishes; exit 1 when a case exceeds one of its bounds or cannot run.
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/realtime_backend.hpp"
#include "app/studies/stress_run.hpp"

namespace valo::app {

Command addStress(CLI::App& app, const GlobalOptions& /*globals*/) {
  struct Options {
    std::string output;
    studies::StressOptions stress;
    bool noLarge = false;
  };
  auto o = std::make_shared<Options>();
  o->stress.backends = builtBackends();
  CLI::App* sub = app.add_subcommand("stress", "Run the numerical-stability catalogue");
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--backends", o->stress.backends, "soft,gl,vulkan")
      ->check(oneOf(kBackendNames))
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--only", o->stress.only, "Run only this case or category (and the case it is measured against)");
  sub->add_flag("--no-large", o->noLarge, "Leave out the 10M-triangle case");
  return {sub, [o] {
            o->stress.large = !o->noLarge;
            o->stress.onCase = [](const studies::StressCaseReport& c) {
              fmt::print("  {:<4} {:<28} {:.1f} s\n", c.passed() ? "ok" : "FAIL", c.name, c.seconds);
              for (const std::string& f : c.failures) fmt::print("         {}\n", f);
            };
            const studies::StressReport r = studies::runStress(o->output, o->stress);
            fmt::print("valo stress: {} of {} cases within their bounds; report in {}\n", r.casesPassed(),
                       r.cases.size(), (std::filesystem::path(o->output) / "stress.md").string());
            return r.passed() ? int(kOk) : int(kGateFailed);
          }};
}

}  // namespace valo::app
