#include "app/suite/html_report.hpp"

#include "app/web/web_page.hpp"

namespace valo::suite {

std::string htmlReport(const SuiteResults& results, const nlohmann::json& json, const std::filesystem::path& output) {
  nlohmann::json images = nlohmann::json::object();
  const auto add = [&](const std::string& path) {
    if (images.contains(path)) return;
    if (auto url = web::pngDataUrl(output / path)) images[path] = *url;
  };
  for (const CaseResult& c : results.cases) {
    if (c.reference) add(c.reference->png);
    if (c.realtime) add(c.realtime->png);
    if (c.files) add(c.files->heatmap), add(c.files->signedMap);
  }
  return web::page(web::Page::SuiteReport, {{"results", json}, {"images", images}});
}

}  // namespace valo::suite
