#pragma once
// Outputs are written atomically (docs/design.md, "Command line"): to a temporary name in the destination's
// folder, then renamed over it, so a failed or interrupted run never leaves a half-written file
// and an earlier output survives a failed rewrite.

#include <filesystem>
#include <functional>
#include <string_view>

namespace valo::scene {

// Calls `write` with a temporary path beside `destination` (same folder, same extension), then
// renames it to `destination`. If `write` throws, the temporary file is removed and the
// exception propagates; `destination` is untouched.
void writeAtomically(const std::filesystem::path& destination,
                     const std::function<void(const std::filesystem::path& temporary)>& write);

void writeTextAtomically(const std::filesystem::path& destination, std::string_view text);

}  // namespace valo::scene
