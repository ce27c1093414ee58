#pragma once
// The reference cache's folder as a whole (docs/suite.md, "Reuse"): entries are KEY.exr, KEY the
// 32 hex digits of a reference key, written atomically (scene/atomic_file.hpp), so any number of
// processes on any number of machines may share one folder with no lock: two writers of one key
// write the same image and the last rename wins. An entry's modification time is its last use
// (a run that reads it touches it). `valo cache stats` and `valo cache prune` work on this.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace valo::suite {

struct CacheEntry {
  std::filesystem::path file;
  std::uintmax_t bytes = 0;
  std::filesystem::file_time_type lastUsed;
};

struct CacheListing {
  std::vector<CacheEntry> entries;  // least recently used first
  std::uintmax_t bytes = 0;
  std::size_t temporaries = 0;  // writes in flight, or left by a killed run
  std::size_t other = 0;        // files that are not entries (never touched by prune)
};

// Whether `name` is an entry's file name: 32 lowercase hex digits and ".exr".
bool isCacheEntryName(const std::string& name);

// Throws scene::InputError when `dir` is not a folder.
CacheListing listCache(const std::filesystem::path& dir);

// Marks an entry used now (its modification time), ignoring failure: the cache works without it.
void touchCacheEntry(const std::filesystem::path& file);

struct PruneOptions {
  std::optional<std::uintmax_t> maxBytes;         // remove the least recently used beyond it
  std::optional<std::chrono::seconds> olderThan;  // remove what was last used longer ago
  bool dryRun = false;
};

struct PruneResult {
  std::vector<CacheEntry> removed;
  std::uintmax_t removedBytes = 0, keptBytes = 0;
  std::size_t kept = 0;
};

// Removes entries by age, then the least recently used until the rest fit; an entry another
// process removed first is simply gone. Readers of a removed entry render the reference again.
PruneResult pruneCache(const std::filesystem::path& dir, const PruneOptions& options);

nlohmann::json toJson(const CacheListing& listing, const std::filesystem::path& dir);

// "20G", "512M", "1.5T", "4096" (bytes; K, M, G, T are powers of 1024) and "30d", "12h", "45m",
// "90s"; nothing when the text is not one.
std::optional<std::uintmax_t> parseSize(const std::string& text);
std::optional<std::chrono::seconds> parseAge(const std::string& text);

}  // namespace valo::suite
