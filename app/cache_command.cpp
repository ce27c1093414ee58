// valo cache stats DIR [--json]
// valo cache prune DIR [--max-size 20G] [--older-than 30d] [--dry-run]
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/suite/reference_cache.hpp"
#include "scene/error.hpp"

namespace valo::app {
namespace {

std::string bytes(std::uintmax_t n) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double x = double(n);
  int u = 0;
  while (x >= 1024 && u < 4) x /= 1024, ++u;
  return u == 0 ? fmt::format("{} B", n) : fmt::format("{:.1f} {}", x, units[u]);
}

}  // namespace

Command addCache(CLI::App& app, const GlobalOptions&) {
  struct Options {
    std::string dir, maxSize, olderThan;
    bool json = false, dryRun = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("cache", "Inspect or prune a reference cache (shared by runs and machines)");
  sub->require_subcommand(1);
  CLI::App* stats = sub->add_subcommand("stats", "Entries, size and age of a cache");
  stats->add_option("dir", o->dir, "Cache folder (a suite's --cache, default OUTDIR/cache)")->required();
  stats->add_flag("--json", o->json, "Print JSON");
  CLI::App* prune = sub->add_subcommand("prune", "Remove entries by age, then the least recently used beyond a size");
  prune->add_option("dir", o->dir, "Cache folder")->required();
  prune->add_option("--max-size", o->maxSize, "Keep at most this much, e.g. 20G (K, M, G, T: powers of 1024)");
  prune->add_option("--older-than", o->olderThan, "Remove entries last used longer ago, e.g. 30d (s, m, h, d)");
  prune->add_flag("--dry-run", o->dryRun, "Say what would be removed, remove nothing");
  return {sub, [o, stats] {
            if (stats->parsed()) {
              const suite::CacheListing listing = suite::listCache(o->dir);
              if (o->json) {
                fmt::print("{}\n", suite::toJson(listing, o->dir).dump(2));
              } else {
                fmt::print("valo cache: {}: {} entries, {}", o->dir, listing.entries.size(), bytes(listing.bytes));
                if (listing.temporaries)
                  fmt::print(", {} writes in flight or left by a killed run", listing.temporaries);
                if (listing.other) fmt::print(", {} other files", listing.other);
                fmt::print("\n");
              }
              return int(kOk);
            }
            suite::PruneOptions options;
            options.dryRun = o->dryRun;
            if (!o->maxSize.empty() && !(options.maxBytes = suite::parseSize(o->maxSize)))
              throw scene::InputError(fmt::format("--max-size: expected a size such as 20G (got \"{}\")", o->maxSize));
            if (!o->olderThan.empty() && !(options.olderThan = suite::parseAge(o->olderThan)))
              throw scene::InputError(
                  fmt::format("--older-than: expected an age such as 30d, 12h, 45m or 90s (got \"{}\")", o->olderThan));
            if (!options.maxBytes && !options.olderThan)
              throw scene::InputError("valo cache prune: give --max-size, --older-than or both");
            const suite::PruneResult r = suite::pruneCache(o->dir, options);
            fmt::print("valo cache: {}: {} {} entries ({}), kept {} ({})\n", o->dir,
                       o->dryRun ? "would remove" : "removed", r.removed.size(), bytes(r.removedBytes), r.kept,
                       bytes(r.keptBytes));
            return int(kOk);
          }};
}

}  // namespace valo::app
