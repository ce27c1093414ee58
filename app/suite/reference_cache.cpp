#include "app/suite/reference_cache.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "scene/error.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

// A number with a unit suffix from `units` (each the multiplier of its letter).
std::optional<double> scaled(const std::string& text, const std::vector<std::pair<char, double>>& units,
                             bool unitRequired) {
  if (text.empty()) return std::nullopt;
  double factor = 1;
  std::string digits = text;
  const char last = char(std::toupper(static_cast<unsigned char>(text.back())));
  const auto unit = std::find_if(units.begin(), units.end(), [&](const auto& u) { return u.first == last; });
  if (unit != units.end()) {
    factor = unit->second;
    digits.pop_back();
  } else if (unitRequired) {
    return std::nullopt;
  }
  double x = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), x);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() || !std::isfinite(x) || x < 0)
    return std::nullopt;
  return x * factor;
}

}  // namespace

bool isCacheEntryName(const std::string& name) {
  return name.size() == 36 && name.ends_with(".exr") &&
         std::all_of(name.begin(), name.begin() + 32, [](char c) { return std::isdigit(c) || (c >= 'a' && c <= 'f'); });
}

CacheListing listCache(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw scene::InputError(fmt::format("{}: is not a cache folder", dir.string()));
  CacheListing listing;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::error_code e;
    if (!it->is_regular_file(e)) continue;
    if (name.starts_with(".") && name.find(".tmp-") != std::string::npos) {
      ++listing.temporaries;
    } else if (isCacheEntryName(name)) {
      CacheEntry entry{it->path(), it->file_size(e), it->last_write_time(e)};
      if (e) continue;  // removed while listed
      listing.bytes += entry.bytes;
      listing.entries.push_back(std::move(entry));
    } else {
      ++listing.other;
    }
  }
  std::sort(listing.entries.begin(), listing.entries.end(),
            [](const CacheEntry& a, const CacheEntry& b) { return a.lastUsed < b.lastUsed; });
  return listing;
}

void touchCacheEntry(const fs::path& file) {
  std::error_code ignored;
  fs::last_write_time(file, fs::file_time_type::clock::now(), ignored);
}

PruneResult pruneCache(const fs::path& dir, const PruneOptions& options) {
  const CacheListing listing = listCache(dir);
  const auto now = fs::file_time_type::clock::now();
  PruneResult result;
  std::uintmax_t remaining = listing.bytes;
  for (const CacheEntry& e : listing.entries) {
    const bool old = options.olderThan && now - e.lastUsed > *options.olderThan;
    const bool over = options.maxBytes && remaining > *options.maxBytes;
    if (!old && !over) {
      ++result.kept;
      result.keptBytes += e.bytes;
      continue;
    }
    std::error_code ec;
    if (!options.dryRun) fs::remove(e.file, ec);  // gone already: another prune was first
    remaining -= e.bytes;
    result.removedBytes += e.bytes;
    result.removed.push_back(e);
  }
  return result;
}

nlohmann::json toJson(const CacheListing& listing, const fs::path& dir) {
  const auto age = [](fs::file_time_type t) {
    return std::chrono::duration<double>(fs::file_time_type::clock::now() - t).count();
  };
  nlohmann::json j = {{"cache", dir.string()},
                      {"entries", listing.entries.size()},
                      {"bytes", listing.bytes},
                      {"temporaries", listing.temporaries},
                      {"other_files", listing.other}};
  if (!listing.entries.empty()) {
    j["least_recently_used_s"] = age(listing.entries.front().lastUsed);
    j["most_recently_used_s"] = age(listing.entries.back().lastUsed);
  }
  return j;
}

std::optional<std::uintmax_t> parseSize(const std::string& text) {
  const double k = 1024;
  const auto bytes = scaled(text, {{'K', k}, {'M', k * k}, {'G', k * k * k}, {'T', k * k * k * k}}, false);
  if (!bytes || *bytes > 1e18) return std::nullopt;
  return std::uintmax_t(*bytes);
}

std::optional<std::chrono::seconds> parseAge(const std::string& text) {
  const auto s = scaled(text, {{'S', 1}, {'M', 60}, {'H', 3600}, {'D', 86400}}, true);
  if (!s || *s > 1e12) return std::nullopt;
  return std::chrono::seconds(std::llround(*s));
}

}  // namespace valo::suite
