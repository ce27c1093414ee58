#include "app/suite/html_report.hpp"

#include <array>
#include <bit>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <set>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <zlib.h>

#include "app/web/web_page.hpp"
#include "compare/image_pair.hpp"
#include "scene/atomic_file.hpp"
#include "scene/image_io.hpp"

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

// Whether a case gets a pixels piece (ReportPixels), given how many already have one.
bool wantsPixels(const CaseResult& c, ReportPixels policy, std::size_t given) {
  if (policy == ReportPixels::None || !c.files || !c.reference || !c.realtime) return false;
  if (std::size_t(c.width) * std::size_t(c.height) > kReportPixelLimit) return false;
  return policy == ReportPixels::All || (c.status != CaseStatus::Pass && given < kReportPixelCases);
}

// The pixels piece of a case (diff_viewer.js, decodePixels): the reference's and the frame's
// linear RGB as the comparison read them (float32, little-endian, rows from the top), then a
// label a pixel from CaseOutputs::ignored (0 judged, 1 in an ignore region, 2 ambiguous), in one
// zlib stream in base64. nullopt where the images are no longer there.
std::optional<std::string> pixelsPiece(const CaseResult& c, const fs::path& output) {
  static_assert(std::endian::native == std::endian::little, "the page reads the floats as little-endian");
  try {
    const auto [a, b] = compare::loadComparedImages(output / c.reference->exr, output / c.realtime->exr);
    const compare::ImagePair pair(a, b);
    const std::size_t n = pair.pixels();
    std::string bytes(25 * n, '\0');
    for (int image = 0; image < 2; ++image) {
      std::vector<float> rgb(3 * n);
      for (int k = 0; k < 3; ++k) {
        const float* plane = pair.plane(image == 1, compare::Channel(k));
        for (std::size_t p = 0; p < n; ++p) rgb[3 * p + std::size_t(k)] = plane[p];
      }
      std::memcpy(bytes.data() + 12 * n * std::size_t(image), rgb.data(), 12 * n);
    }
    if (!c.files->ignored.empty()) {
      const scene::Image ignored = scene::readImage(output / c.files->ignored).image;
      if (std::size_t(ignored.width()) * std::size_t(ignored.height()) != n) return std::nullopt;
      for (int y = 0; y < ignored.height(); ++y)
        for (int x = 0; x < ignored.width(); ++x)
          bytes[24 * n + std::size_t(y) * std::size_t(ignored.width()) + std::size_t(x)] =
              ignored.at(x, y, 2) > 0.5f   ? 1
              : ignored.at(x, y, 0) > 0.5f ? 2
                                           : 0;
    }
    uLongf size = compressBound(uLong(bytes.size()));
    std::string packed(size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(bytes.data()),
                  uLong(bytes.size()), Z_BEST_SPEED) != Z_OK)
      return std::nullopt;
    packed.resize(size);
    return json{{"width", pair.width()}, {"height", pair.height()}, {"data", web::base64(packed)}}.dump();
  } catch (const std::exception&) {
    return std::nullopt;  // the page shows the PNGs and says it holds no values of the case
  }
}

}  // namespace

void writeReport(const SuiteResults& results, const fs::path& output, const ReportOptions& options) {
  const bool selfContained = options.selfContained;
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
  page["pixels"] = json::array();  // the cases with a pixels piece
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
      if (c.contains("files"))
        for (const char* key : {"heatmap", "signed", "ignored"}) addImage(c["files"], key);
    }
    if (wantsPixels(results.cases[i], options.pixels, page["pixels"].size()))
      if (const auto pixels = pixelsPiece(results.cases[i], output)) {
        emit(fmt::format("pixels-{}", i), *pixels);
        page["pixels"].push_back(i);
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
