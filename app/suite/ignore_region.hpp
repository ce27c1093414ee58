#pragma once
// Regions of a scene's images that a suite leaves out of every metric (the scene entry's
// "ignore", docs/gating.md, "Ignoring a region"): a rectangle or a mask image, each with a
// mandatory note and an expiry date, as Skia Gold's ignore rules. An ignore past its date no
// longer applies and fails its cases, so nothing stays ignored because it was forgotten.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "compare/gate.hpp"
#include "scene/image.hpp"
#include "scene/json_reader.hpp"

namespace valo::suite {

struct IgnoreRegion {
  // In pixels of a width × height image (the rectangle's "size", else the scene's camera; a
  // mask's own size). A case of another size ignores the pixels whose centres, scaled into that
  // frame, fall in the region.
  int width = 0, height = 0;
  std::optional<std::array<int, 4>> rect;    // x, y, w, h
  std::shared_ptr<const scene::Image> mask;  // ignores where its first channel is above 0.5
  std::string maskFile, maskDigest;
  std::string note;
  std::string expires;  // YYYY-MM-DD, the last day it applies (UTC)

  std::string describe() const;  // "rect [10, 20, 30, 40]" or "mask FILE"
};

// Reads a scene entry's "ignore" array. `width` and `height` are the scene camera's; mask files
// resolve against `folder`. Throws scene::InputError naming the key.
std::vector<IgnoreRegion> readIgnoreRegions(const scene::JsonNode& node, int width, int height,
                                            const std::filesystem::path& folder);

// Today's date in UTC, YYYY-MM-DD (ISO 8601 strings compare as dates).
std::string todayUtc();
// A YYYY-MM-DD date that exists (2027-02-30 does not).
bool validDate(const std::string& text);

inline bool expired(const IgnoreRegion& region, const std::string& today) { return today > region.expires; }

// The pixels of a width × height image that the regions in force `today` ignore (1: ignored),
// or an empty vector when none is.
std::vector<std::uint8_t> ignoredPixels(const std::vector<IgnoreRegion>& regions, int width, int height,
                                        const std::string& today);

// A failed gate term for each expired region: it fails the case until it is renewed or removed.
std::vector<compare::GateResult> expiredIgnores(const std::vector<IgnoreRegion>& regions, const std::string& today);

// What of the regions a case's key depends on: each region, and whether it has expired.
std::string ignoreKey(const std::vector<IgnoreRegion>& regions, const std::string& today);

}  // namespace valo::suite
