#pragma once
// Outputs are written atomically (docs/design.md, "Command line"): to a temporary name in the destination's
// folder, then renamed over it, so a failed or interrupted run never leaves a half-written file
// and an earlier output survives a failed rewrite.
//
// Temporaries are named ".STEM.tmp-PID.HOST-N.EXT". They are removed when the write fails, when valo
// is stopped by SIGINT, SIGTERM or SIGHUP (removeTemporariesOnSignal), and, after a kill -9 or a
// crash, by the next valo that writes into the same folder: a temporary whose process is gone is
// stale.

#include <filesystem>
#include <functional>
#include <string_view>

namespace valo::scene {

// Calls `write` with a temporary path beside `destination` (same folder, same extension), then
// renames it to `destination`. If `write` throws, the temporary file is removed and the
// exception propagates; `destination` is untouched. The first write into a folder removes the
// stale temporaries there.
void writeAtomically(const std::filesystem::path& destination,
                     const std::function<void(const std::filesystem::path& temporary)>& write);

void writeTextAtomically(const std::filesystem::path& destination, std::string_view text);

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the temporaries being written,
// then end the process by the same signal (so its exit status still says how it ended).
void removeTemporariesOnSignal();

// Removes the temporaries in `folder` whose writing process no longer runs; returns how many.
std::size_t removeStaleTemporaries(const std::filesystem::path& folder);

}  // namespace valo::scene
