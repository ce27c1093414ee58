#include "app/suite/html_report.hpp"

#include <fstream>
#include <iterator>
#include <string_view>

#include "suite_report_assets.hpp"  // generated: report_html, report_css, report_js, chart_umd_js

namespace valo::suite {
namespace {

// RFC 4648 base64, for data: URLs.
std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16 | unsigned(std::uint8_t(bytes[i + 1])) << 8 | std::uint8_t(bytes[i + 2]);
    for (int s : {18, 12, 6, 0}) out += kDigits[(v >> s) & 63];
  }
  if (const std::size_t rest = bytes.size() - i) {
    const unsigned v = unsigned(std::uint8_t(bytes[i])) << 16 | (rest == 2 ? unsigned(std::uint8_t(bytes[i + 1])) << 8 : 0u);
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += rest == 2 ? kDigits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

void replace(std::string& text, std::string_view marker, std::string_view with) {
  const auto at = text.find(marker);
  if (at != std::string::npos) text.replace(at, marker.size(), with);
}

}  // namespace

std::string htmlReport(const nlohmann::json& results, const std::filesystem::path& output) {
  nlohmann::json images = nlohmann::json::object();
  const auto add = [&](const nlohmann::json& path) {
    if (!path.is_string() || images.contains(path.get<std::string>())) return;
    std::ifstream in(output / path.get<std::string>(), std::ios::binary);
    if (!in) return;
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    images[path.get<std::string>()] = "data:image/png;base64," + base64(bytes);
  };
  for (const auto& c : results["cases"]) {
    if (c.contains("reference")) add(c["reference"]["png"]);
    if (c.contains("realtime")) add(c["realtime"]["png"]);
    if (c.contains("files")) add(c["files"]["heatmap"]), add(c["files"]["signed"]);
  }
  std::string payload = nlohmann::json({{"results", results}, {"images", images}}).dump();
  // Inside <script>, "</" could end the element; "<\/" is the same JSON string.
  for (std::size_t at = 0; (at = payload.find("</", at)) != std::string::npos; at += 3) payload.replace(at, 2, "<\\/");

  // Last marker first: each one searched for lies before everything inserted so far.
  std::string page = html::report_html;
  replace(page, "/*VALO_JS*/", html::report_js);
  replace(page, "/*VALO_DATA*/", payload);
  replace(page, "/*VALO_CHARTJS*/", html::chart_umd_js);
  replace(page, "/*VALO_CSS*/", html::report_css);
  return page;
}

}  // namespace valo::suite
