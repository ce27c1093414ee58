#pragma once
// Self-contained HTML pages: a template with its data, styles, Chart.js and script inlined, and
// images as data: URLs (so a page opened from disk can read their pixels). The pages themselves
// are app/web/*.html|css|js, embedded at build time.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace valo::web {

enum class Page { SuiteReport, Bench, FiguresSweep };

// The page with `data` available to its script as JSON (the element #valo-data).
std::string page(Page which, const nlohmann::json& data);

// RFC 4648 base64.
std::string base64(std::string_view bytes);

// "data:image/png;base64,..." of a PNG file; nullopt when it cannot be read.
std::optional<std::string> pngDataUrl(const std::filesystem::path& file);

}  // namespace valo::web
