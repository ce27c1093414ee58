#include "app/studies/figures_sweep.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "app/web/web_page.hpp"
#include "compare/metrics.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/scene_file.hpp"

namespace valo::studies {
namespace fs = std::filesystem;
namespace {

std::string folderFor(int tessellation) { return fmt::format("tessellation-{:05}", tessellation); }

// RFC 4180: a field in double quotes, its own quotes doubled.
std::string csvField(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

bool FiguresSweep::allHold() const {
  return std::all_of(runs.begin(), runs.end(), [](const ThesisFigures& r) { return r.allHold(); });
}

nlohmann::json toJson(const FiguresSweep& sweep) {
  nlohmann::json claims = nlohmann::json::array();
  for (std::size_t run = 0; run < sweep.runs.size(); ++run) {
    const nlohmann::json figures = toJson(sweep.runs[run]);
    for (std::size_t k = 0; k < figures["claims"].size(); ++k) {
      const nlohmann::json& c = figures["claims"][k];
      if (run == 0)
        claims.push_back({{"claim", c["claim"]},
                          {"criterion", c["criterion"]},
                          {"measure", c["measure"]["pointer"]},
                          {"bound", c["measure"]["bound"]},
                          {"points", nlohmann::json::array()}});
      claims[k]["points"].push_back({{"tessellation", sweep.tessellations[run]},
                                     {"triangles", sweep.runs[run].triangles},
                                     {"value", c["measure"]["value"]},
                                     {"holds", c["holds"]},
                                     {"verdict", c["verdict"]},
                                     {"command", c["command"]},
                                     {"folder", folderFor(sweep.tessellations[run])}});
    }
  }
  return {{"schema", "valo.figures-sweep/1"}, {"command", sweep.command}, {"claims", claims}};
}

FiguresSweep figuresSweep(const fs::path& dataDir, const scene::DataPath& dataPath, const fs::path& out,
                          FiguresOptions options, const std::vector<int>& tessellations) {
  FiguresSweep sweep;
  sweep.tessellations = tessellations;
  std::sort(sweep.tessellations.begin(), sweep.tessellations.end());
  sweep.tessellations.erase(std::unique(sweep.tessellations.begin(), sweep.tessellations.end()),
                            sweep.tessellations.end());
  const fs::path file = options.scene.empty() ? dataDir / "scenes" / "thesis-sphere.json" : options.scene;
  const scene::Scene s = scene::loadScene(file, dataPath);
  if (std::all_of(s.objects.begin(), s.objects.end(),
                  [](const scene::Object& o) { return std::holds_alternative<scene::MeshShape>(o.shape); }))
    throw scene::InputError(fmt::format(
        "{}: --sweep varies the tessellation of analytic shapes, and the scene has only meshes", file.string()));
  for (const int n : sweep.tessellations) {
    options.tessellation = n;
    sweep.runs.push_back(thesisFigures(dataDir, dataPath, out / folderFor(n), options));
  }
  sweep.command = fmt::format("valo figures -o OUT --backend {} --rounds {}", options.backend, options.rounds);
  if (!options.scene.empty()) sweep.command += fmt::format(" --scene {}", options.scene.string());
  if (options.width > 0) sweep.command += fmt::format(" --size {}x{}", options.width, options.height);
  sweep.command += " --sweep " + fmt::format("{}", fmt::join(sweep.tessellations, ","));

  const nlohmann::json json = toJson(sweep);
  std::string csv = "claim,measure,bound,tessellation,triangles,value,holds,verdict\n";
  for (const auto& c : json["claims"])
    for (const auto& p : c["points"])
      csv += fmt::format("{},{},{},{},{},{},{},{}\n", csvField(c["claim"]), csvField(c["measure"]),
                         c["bound"].get<double>(), p["tessellation"].get<int>(), p["triangles"].get<std::size_t>(),
                         p["value"].dump(), p["holds"].get<bool>() ? 1 : 0, csvField(p["verdict"]));
  scene::writeTextAtomically(out / "sweep.json", json.dump(2) + "\n");
  scene::writeTextAtomically(out / "sweep.csv", csv);
  scene::writeTextAtomically(out / "sweep.html", web::page(web::Page::FiguresSweep, json));
  return sweep;
}

}  // namespace valo::studies
