#include "app/suite/html_report.hpp"

#include <array>
#include <cstdlib>
#include <set>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "app/web/web_page.hpp"
#include "scene/atomic_file.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

// The masks of a case's metrics (a piece each) and, per channel, the statistics the table shows
// (app/web/report.js reads them in this order).
constexpr std::array<const char*, 4> kMasks{"interior", "silhouette", "all", "background"};
constexpr std::array<const char*, 5> kChannels{"rgb", "y", "r", "g", "b"};
constexpr std::array<const char*, 8> kStats{"mae", "rmse", "max", "psnr", "p99", "p999", "relmse", "smape"};

// A value as the table shows it: six significant digits are more than it prints, and make the
// metrics pieces a third of the size. Non-numbers ("nan", "inf" as results.json writes them,
// null) are kept.
json shown(const json& v) {
  if (!v.is_number_float()) return v;
  return std::strtod(fmt::format("{:.6g}", v.get<double>()).c_str(), nullptr);
}

json valueAt(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? json() : shown(*it);
}

// One row of the case table: what the summary, filters and sorting of the whole suite need.
const std::vector<std::string> kColumns{
    "id",    "status", "scene",   "technique", "lighting",  "backend", "interpolation", "tessellation",
    "width", "height", "against", "ms",        "reference", "change",  "failed"};

json row(const json& c) {
  json failed = json::array(), change;
  for (const json& g : c.value("gates", json::array()))
    if (!g.value("pass", false)) failed.push_back(g.value("term", ""));
  if (const auto r = c.find("regressions"); r != c.end() && r->is_array())
    for (const json& t : *r) {
      if (!t.value("pass", false)) failed.push_back("regression " + t.value("term", ""));
      if (change.is_null() && t.contains("change") && !t["change"].is_null()) change = shown(t["change"]);
    }
  const json none;
  const json& realtime = c.contains("realtime") ? c["realtime"] : none;
  const json& reference = c.contains("reference") ? c["reference"] : none;
  return json::array(
      {c.at("id"), c.at("status"), c.at("scene"), c.at("technique"), c.at("lighting"), c.at("backend"),
       c.at("interpolation"), c.at("tessellation"), c.at("width"), c.at("height"), c.at("against"),
       realtime.is_null() ? json() : shown(realtime.at("ms")),
       !reference.is_null() ? reference.at("source") : json(c.value("incremental", false) ? "unchanged" : ""), change,
       failed});
}

// A case's metrics of one mask: [pixels, ssim, flip mean, then kStats of each of kChannels], or
// null when it was not compared.
json maskMetrics(const json& c, const char* mask) {
  const auto metrics = c.find("metrics");
  if (metrics == c.end() || !metrics->contains(mask)) return json();
  const json& m = (*metrics)[mask];
  json out =
      json::array({valueAt(m, "pixels"), valueAt(m, "ssim"), m.contains("flip") ? valueAt(m["flip"], "mean") : json()});
  for (const char* channel : kChannels)
    for (const char* stat : kStats) out.push_back(m.contains(channel) ? valueAt(m[channel], stat) : json());
  return out;
}

// A case's record as the detail view shows it: all but the metrics (in the mask pieces) and the
// digests (for valo merge and --incremental only).
json detail(const json& c) {
  json d = c;
  d.erase("metrics");
  d.erase("digests");
  return d;
}

}  // namespace

void writeReport(const SuiteResults& results, const fs::path& output, bool selfContained) {
  const fs::path dir = output / "report", data = dir / "data";
  json page = {{"results", headerJson(results)},
               {"columns", kColumns},
               {"rows", json::array()},
               {"block", kReportBlock},
               {"masks", kMasks},
               {"channels", kChannels},
               {"stats", kStats}};
  page["results"].erase("cases");
  if (selfContained)
    page["inline"] = json::object(), page["images"] = json::object();
  else
    fs::create_directories(data);

  std::set<std::string> written;
  // A piece: a script handing its payload (JSON text) to the page (report.js, valoPiece), or inlined.
  const auto emit = [&](const std::string& name, const std::string& payload) {
    if (selfContained) {
      page["inline"][name] = json::parse(payload);
      return;
    }
    const std::string file = name + ".js";
    scene::writeTextAtomically(data / file, fmt::format("valoPiece({},{});\n", json(name).dump(), payload));
    written.insert(file);
  };
  const auto addImage = [&](const json& record, const char* key) {
    const auto path = record.find(key);
    if (path == record.end()) return;
    const std::string file = *path;
    if (json& images = page["images"]; !images.contains(file))
      if (auto url = web::pngDataUrl(output / file)) images[file] = *url;
  };
  // The metrics pieces grow as text, a case at a time: as documents they would take ten times
  // the memory (they are most of a large suite's report).
  const std::size_t n = results.cases.size();
  std::map<std::string, std::string> metrics;
  for (const char* mask : kMasks) metrics[mask].reserve(n * 450 + 2);  // about what a case takes
  json block = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const json c = toJson(results.cases[i]);
    page["rows"].push_back(row(c));
    for (const char* mask : kMasks) {
      std::string& text = metrics[mask];
      text += i ? ',' : '[';
      text += maskMetrics(c, mask).dump();
    }
    if (selfContained) {
      for (const char* r : {"reference", "realtime"})
        if (c.contains(r)) addImage(c[r], "png");
      if (c.contains("files")) addImage(c["files"], "heatmap"), addImage(c["files"], "signed");
    }
    block.push_back(detail(c));
    if (block.size() == kReportBlock || i + 1 == n)
      emit(fmt::format("cases-{}", i / kReportBlock), std::exchange(block, json::array()).dump());
  }
  for (const char* mask : kMasks) {
    std::string& text = metrics[mask];
    text += n ? "]" : "[]";
    emit(std::string("metrics-") + mask, text);
  }
  scene::writeTextAtomically(dir / "index.html", web::page(web::Page::SuiteReport, page));
  // What an earlier report left that this one does not name (a larger suite's blocks; every
  // piece, for a self-contained report).
  if (fs::is_directory(data)) {
    for (const fs::directory_entry& e : fs::directory_iterator(data))
      if (e.path().extension() == ".js" && !written.count(e.path().filename().string())) fs::remove(e.path());
    if (fs::is_empty(data)) fs::remove(data);
  }
}

}  // namespace valo::suite
