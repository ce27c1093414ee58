#include "app/studies/sweep_report.hpp"

#include <fmt/format.h>

#include "compare/metrics.hpp"

namespace valo::studies {
namespace {

using compare::jsonNumber;

nlohmann::json toJson(const SweepPoint& p) {
  const StageMs& st = p.stages;
  return {{"id", p.id},
          {"technique", p.technique},
          {"lighting", p.lighting},
          {"backend", p.backend},
          {"tessellation", p.tessellation},
          {"triangles", p.triangles},
          {"drawn", p.drawn},
          {"frames", p.frames},
          {"frame_ms", st.frame},
          {"stages_ms",
           {{"vertex", st.vertex},
            {"setup", st.setup},
            {"raster", st.raster},
            {"shade", st.shade},
            {"frame", st.frame},
            {"gpu", st.gpu}}},
          {"interior_rmse", jsonNumber(p.interiorRmse)},
          {"interior_max", jsonNumber(p.interiorMax)},
          {"flip_mean", jsonNumber(p.flipMean)},
          {"silhouette_pixels", p.silhouettePixels},
          {"pareto", p.pareto}};
}

nlohmann::json toJson(const EqualError& e, const std::vector<SweepPoint>& points) {
  if (!e.firstPoint) return {{"reached", false}, {"reason", e.reason}};
  const SweepPoint& first = points[*e.firstPoint];
  nlohmann::json j = {{"reached", true},
                      {"first_point", first.id},
                      {"first_point_triangles", first.triangles},
                      {"first_point_ms", first.stages.frame},
                      {"triangles", e.triangles},
                      {"frame_ms", e.frameMs}};
  if (e.trianglesOverPhong) j["triangles_over_phong"] = *e.trianglesOverPhong;
  return j;
}

nlohmann::json toJson(const LightingAnalysis& a, const std::vector<SweepPoint>& points) {
  nlohmann::json pareto = nlohmann::json::array(), cheapest = nlohmann::json::array(), equal = nlohmann::json::array();
  for (std::size_t i : a.pareto) pareto.push_back(points[i].id);
  for (const TargetAnswer& t : a.targets) {
    if (t.cheapest) {
      const SweepPoint& p = points[*t.cheapest];
      cheapest.push_back({{"target", t.target},
                          {"point", p.id},
                          {"frame_ms", p.stages.frame},
                          {"interior_rmse", jsonNumber(p.interiorRmse)}});
    } else {
      cheapest.push_back({{"target", t.target}, {"point", nullptr}});
    }
    nlohmann::json techniques = nlohmann::json::object();
    for (const auto& [technique, e] : t.equalError) techniques[technique] = toJson(e, points);
    equal.push_back({{"target", t.target}, {"techniques", techniques}});
  }
  return {{"pareto", pareto}, {"cheapest_below", cheapest}, {"equal_error", equal}};
}

}  // namespace

nlohmann::json toJson(const SweepReport& report) {
  nlohmann::json references = nlohmann::json::object(), points = nlohmann::json::array(),
                 errors = nlohmann::json::array(), analysis = nlohmann::json::object();
  for (const auto& [model, r] : report.references)
    references[model] = {{"ms", r.ms}, {"width", r.width}, {"height", r.height}};
  for (const SweepPoint& p : report.points) points.push_back(toJson(p));
  for (const SweepError& e : report.errors) errors.push_back({{"id", e.id}, {"error", e.error}});
  for (const auto& [model, a] : report.analysis) analysis[model] = toJson(a, report.points);
  return {{"schema", "valo.bench/1"}, {"scene", report.scene}, {"frames", report.frames}, {"references", references},
          {"points", points},         {"errors", errors},      {"analysis", analysis}};
}

std::string csv(const SweepReport& report) {
  std::string out =
      "id,technique,lighting,backend,tessellation,triangles,frame_ms,vertex_ms,setup_ms,raster_ms,shade_ms,"
      "interior_rmse,interior_max,flip_mean,silhouette_pixels,pareto\n";
  for (const SweepPoint& p : report.points) {
    const StageMs& st = p.stages;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", p.id, p.technique, p.lighting, p.backend,
                       p.tessellation, p.triangles, st.frame, st.vertex, st.setup, st.raster, st.shade,
                       jsonNumber(p.interiorRmse).dump(), jsonNumber(p.interiorMax).dump(),
                       jsonNumber(p.flipMean).dump(), p.silhouettePixels, p.pareto ? 1 : 0);
  }
  return out;
}

}  // namespace valo::studies
