#include "app/suite/html_report.hpp"

#include "app/web/web_page.hpp"

namespace valo::suite {

std::string htmlReport(const nlohmann::json& results, const std::filesystem::path& output) {
  nlohmann::json images = nlohmann::json::object();
  const auto add = [&](const nlohmann::json& path) {
    if (!path.is_string() || images.contains(path.get<std::string>())) return;
    if (auto url = web::pngDataUrl(output / path.get<std::string>())) images[path.get<std::string>()] = *url;
  };
  for (const auto& c : results["cases"]) {
    if (c.contains("reference")) add(c["reference"]["png"]);
    if (c.contains("realtime")) add(c["realtime"]["png"]);
    if (c.contains("files")) add(c["files"]["heatmap"]), add(c["files"]["signed"]);
  }
  return web::page(web::Page::SuiteReport, {{"results", results}, {"images", images}});
}

}  // namespace valo::suite
