#include "app/studies/time_error_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <variant>

#include <fmt/format.h>

#include "app/realtime_backend.hpp"
#include "app/web/web_page.hpp"
#include "compare/compare.hpp"
#include "reference/reference.hpp"
#include "scene/atomic_file.hpp"

namespace valo::studies {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

bool hasAnalyticShape(const scene::Scene& s) {
  return std::any_of(s.objects.begin(), s.objects.end(),
                     [](const scene::Object& o) { return !std::holds_alternative<scene::MeshShape>(o.shape); });
}

// log-log interpolation of y at x between (x0, y0) and (x1, y1).
double logLerp(double x, double x0, double y0, double x1, double y1) {
  if (x0 == x1) return y1;
  const double t = (std::log(x) - std::log(x0)) / (std::log(x1) - std::log(x0));
  return std::exp(std::log(y0) + t * (std::log(y1) - std::log(y0)));
}

// Per technique (soft backend, else the first), the triangles and frame time to reach interior
// RMSE ≤ target: the first sweep point that does, and the log-log interpolation between it and
// the point before.
nlohmann::json equalError(const std::vector<const nlohmann::json*>& points, double target) {
  nlohmann::json out = nlohmann::json::object();
  std::map<std::string, std::vector<const nlohmann::json*>> byTechnique;
  for (const nlohmann::json* p : points)
    if ((*p)["backend"] == points.front()->at("backend"))
      byTechnique[(*p)["technique"].get<std::string>()].push_back(p);
  for (auto& [technique, list] : byTechnique) {
    std::sort(list.begin(), list.end(), [](auto* a, auto* b) { return (*a)["triangles"] < (*b)["triangles"]; });
    nlohmann::json r = {{"reached", false}};
    for (std::size_t i = 0; i < list.size(); ++i) {
      const nlohmann::json& p = *list[i];
      const double e = p["interior_rmse"];
      if (!(e <= target)) continue;
      r = {{"reached", true},
           {"first_point", p["id"]},
           {"first_point_triangles", p["triangles"]},
           {"first_point_ms", p["frame_ms"]}};
      double triangles = p["triangles"].get<double>(), ms = p["frame_ms"];
      if (i > 0) {
        const nlohmann::json& q = *list[i - 1];
        const double eq = q["interior_rmse"];
        triangles = logLerp(target, eq, q["triangles"].get<double>(), e, p["triangles"].get<double>());
        ms = logLerp(triangles, q["triangles"].get<double>(), q["frame_ms"].get<double>(), p["triangles"].get<double>(),
                     p["frame_ms"].get<double>());
      }
      r["triangles"] = triangles;
      r["frame_ms"] = ms;
      break;
    }
    if (!r["reached"].get<bool>())
      r["reason"] = fmt::format("not reached up to {} triangles", (*list.back())["triangles"].get<std::size_t>());
    out[technique] = r;
  }
  if (out.contains("phong") && out["phong"]["reached"].get<bool>())
    for (auto& [technique, r] : out.items())
      if (r["reached"].get<bool>())
        r["triangles_over_phong"] = r["triangles"].get<double>() / out["phong"]["triangles"].get<double>();
  return out;
}

}  // namespace

nlohmann::json timeErrorSweep(const scene::Scene& scene, const SweepOptions& o, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const std::vector<int> tessellations = hasAnalyticShape(scene) ? o.tessellations : std::vector<int>{0};
  const std::size_t total = tessellations.size() * o.techniques.size() * o.lighting.size() * o.backends.size();
  std::size_t done = 0;
  nlohmann::json points = nlohmann::json::array(), errors = nlohmann::json::array(),
                 references = nlohmann::json::object();

  for (scene::LightingModel model : o.lighting) {
    const scene::Scene s = scene::sceneForFrame(scene, o.width, o.height, model);
    const reference::ReferenceResult exact = reference::renderReference(s, {});
    references[scene::lightingModelName(model)] = {
        {"ms", exact.stats.frameMs}, {"width", exact.image.width()}, {"height", exact.image.height()}};
    const compare::ComparedImage ref{exact.image, compare::Encoding::Linear, "exact"};
    for (const std::string& backend : o.backends)
      for (realtime::Shading technique : o.techniques)
        for (int tessellation : tessellations) {
          const std::string id =
              fmt::format("{}.{}.{}{}", realtime::shadingName(technique), scene::lightingModelName(model), backend,
                          tessellation ? fmt::format(".t{}", tessellation) : "");
          realtime::RasterOptions options;
          options.shading = technique;
          options.segments = tessellation;
          try {
            const app::FrameRenderer frame = app::makeRenderer(s, options, backend);
            realtime::RasterResult r = frame({});  // warm-up: first-touch page faults, GL compilation
            std::map<std::string, std::vector<double>> stages;
            for (int i = 0; i < o.frames; ++i) {
              r = frame(std::move(r.image));
              const realtime::RasterStats& st = r.stats;
              for (const auto& [k, v] : {std::pair{"vertex", st.vertexMs},
                                         {"setup", st.setupMs},
                                         {"raster", st.rasterMs},
                                         {"shade", st.shadeMs},
                                         {"frame", st.frameMs},
                                         {"gpu", st.gpuMs}})
                stages[k].push_back(v);
            }
            nlohmann::json stageMs = nlohmann::json::object();
            for (const auto& [k, v] : stages) stageMs[k] = median(v);
            const compare::ComparedImage test{r.image, compare::Encoding::Linear, id};
            const compare::ImagePair pair(ref, test);
            compare::CompareOptions co;
            co.ssim = false;
            const compare::Comparison c = compare::compareImages(pair, co);
            const auto& interior = c.stats(compare::Mask::Interior);
            points.push_back({{"id", id},
                              {"technique", realtime::shadingName(technique)},
                              {"lighting", scene::lightingModelName(model)},
                              {"backend", backend},
                              {"tessellation", tessellation},
                              {"triangles", r.stats.triangles},
                              {"drawn", r.stats.drawn},
                              {"frames", o.frames},
                              {"frame_ms", stageMs["frame"]},
                              {"stages_ms", stageMs},
                              {"interior_rmse", compare::jsonNumber(interior.rmse)},
                              {"interior_max", compare::jsonNumber(interior.max)},
                              {"flip_mean", compare::jsonNumber(c.metrics[int(compare::Mask::All)].flip->mean)},
                              {"silhouette_pixels", c.metrics[int(compare::Mask::Silhouette)].pixels},
                              {"pareto", false}});
            if (o.progress)
              o.progress(++done, total,
                         fmt::format("{:<28} {:>9} tris {:9.3f} ms  RMSE {:.3g}", id, r.stats.triangles,
                                     stageMs["frame"].get<double>(), interior.rmse));
          } catch (const std::exception& e) {
            errors.push_back({{"id", id}, {"error", e.what()}});
            if (o.progress) o.progress(++done, total, fmt::format("{:<28} error: {}", id, e.what()));
          }
        }
  }

  // Per lighting model: the Pareto frontier of (frame time, interior RMSE), the cheapest point
  // under each error target, and equal-error triangle counts.
  nlohmann::json analysis = nlohmann::json::object();
  for (scene::LightingModel model : o.lighting) {
    const std::string name = scene::lightingModelName(model);
    std::vector<nlohmann::json*> mine;
    for (auto& p : points)
      if (p["lighting"] == name && p["interior_rmse"].is_number()) mine.push_back(&p);
    if (mine.empty()) continue;
    std::sort(mine.begin(), mine.end(), [](auto* a, auto* b) {
      return (*a)["frame_ms"] != (*b)["frame_ms"] ? (*a)["frame_ms"] < (*b)["frame_ms"]
                                                  : (*a)["interior_rmse"] < (*b)["interior_rmse"];
    });
    double best = std::numeric_limits<double>::infinity();
    nlohmann::json frontier = nlohmann::json::array();
    for (nlohmann::json* p : mine)
      if ((*p)["interior_rmse"].get<double>() < best) {
        best = (*p)["interior_rmse"];
        (*p)["pareto"] = true;
        frontier.push_back((*p)["id"]);
      }
    nlohmann::json cheapest = nlohmann::json::array(), equal = nlohmann::json::array();
    const std::vector<const nlohmann::json*> view(mine.begin(), mine.end());
    for (double target : o.errorTargets) {
      const auto it = std::find_if(mine.begin(), mine.end(), [&](const nlohmann::json* p) {
        return (*p)["interior_rmse"].get<double>() <= target;
      });
      cheapest.push_back(it == mine.end() ? nlohmann::json{{"target", target}, {"point", nullptr}}
                                          : nlohmann::json{{"target", target},
                                                           {"point", (**it)["id"]},
                                                           {"frame_ms", (**it)["frame_ms"]},
                                                           {"interior_rmse", (**it)["interior_rmse"]}});
      equal.push_back({{"target", target}, {"techniques", equalError(view, target)}});
    }
    analysis[name] = {{"pareto", frontier}, {"cheapest_below", cheapest}, {"equal_error", equal}};
  }

  const nlohmann::json result = {{"schema", "valo.bench/1"}, {"scene", scene.file.string()},
                                 {"frames", o.frames},       {"references", references},
                                 {"points", points},         {"errors", errors},
                                 {"analysis", analysis}};
  scene::writeTextAtomically(out / "bench.json", result.dump(2) + "\n");
  std::string csv =
      "id,technique,lighting,backend,tessellation,triangles,frame_ms,vertex_ms,setup_ms,raster_ms,shade_ms,"
      "interior_rmse,interior_max,flip_mean,silhouette_pixels,pareto\n";
  for (const auto& p : points) {
    const auto& st = p["stages_ms"];
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p["id"].get<std::string>(),
                       p["technique"].get<std::string>(), p["lighting"].get<std::string>(),
                       p["backend"].get<std::string>(), p["tessellation"].get<int>(), p["triangles"].get<std::size_t>(),
                       p["frame_ms"].get<double>(), st["vertex"].get<double>(), st["setup"].get<double>(),
                       st["raster"].get<double>(), st["shade"].get<double>(), p["interior_rmse"].dump(),
                       p["interior_max"].dump(), p["flip_mean"].dump(), p["silhouette_pixels"].get<std::size_t>(),
                       p["pareto"].get<bool>() ? 1 : 0);
  }
  scene::writeTextAtomically(out / "bench.csv", csv);
  scene::writeTextAtomically(out / "index.html", web::page(web::Page::Bench, result));
  return result;
}

}  // namespace valo::studies
