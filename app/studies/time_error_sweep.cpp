#include "app/studies/time_error_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <variant>

#include <fmt/format.h>

#include "app/realtime_backend.hpp"
#include "app/studies/sweep_report.hpp"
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

// Per technique (on `backend`), the triangles and frame time to reach interior RMSE ≤ target: the
// first sweep point that does, and the log-log interpolation between it and the point before.
std::map<std::string, EqualError> equalError(const std::vector<SweepPoint>& points,
                                             const std::vector<std::size_t>& finite, const std::string& backend,
                                             double target) {
  std::map<std::string, std::vector<std::size_t>> byTechnique;
  for (std::size_t i : finite)
    if (points[i].backend == backend) byTechnique[points[i].technique].push_back(i);
  std::map<std::string, EqualError> out;
  for (auto& [technique, list] : byTechnique) {
    std::stable_sort(list.begin(), list.end(),
                     [&](std::size_t a, std::size_t b) { return points[a].triangles < points[b].triangles; });
    EqualError& r = out[technique];
    const auto reached =
        std::find_if(list.begin(), list.end(), [&](std::size_t i) { return points[i].interiorRmse <= target; });
    if (reached == list.end()) {
      r.reason = fmt::format("not reached up to {} triangles", points[list.back()].triangles);
      continue;
    }
    const SweepPoint& p = points[*reached];
    r.firstPoint = *reached;
    r.triangles = double(p.triangles), r.frameMs = p.stages.frame;
    if (reached != list.begin()) {
      const SweepPoint& q = points[*(reached - 1)];
      r.triangles = logLerp(target, q.interiorRmse, double(q.triangles), p.interiorRmse, double(p.triangles));
      r.frameMs = logLerp(r.triangles, double(q.triangles), q.stages.frame, double(p.triangles), p.stages.frame);
    }
  }
  if (const auto phong = out.find("phong"); phong != out.end() && phong->second.firstPoint)
    for (auto& [technique, r] : out)
      if (r.firstPoint) r.trianglesOverPhong = r.triangles / phong->second.triangles;
  return out;
}

// Per lighting model: the Pareto frontier of (frame time, interior RMSE), the cheapest point
// under each error target, and equal-error triangle counts. Marks the frontier's points.
LightingAnalysis analyse(std::vector<SweepPoint>& points, const std::string& lighting, const SweepOptions& o) {
  std::vector<std::size_t> mine;  // the model's points with a finite error, by frame time then error
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].lighting == lighting && std::isfinite(points[i].interiorRmse)) mine.push_back(i);
  std::stable_sort(mine.begin(), mine.end(), [&](std::size_t a, std::size_t b) {
    const SweepPoint &p = points[a], &q = points[b];
    return p.stages.frame != q.stages.frame ? p.stages.frame < q.stages.frame : p.interiorRmse < q.interiorRmse;
  });
  LightingAnalysis a;
  double best = INFINITY;
  for (std::size_t i : mine)
    if (points[i].interiorRmse < best) {
      best = points[i].interiorRmse;
      points[i].pareto = true;
      a.pareto.push_back(i);
    }
  for (double target : o.errorTargets) {
    TargetAnswer& t = a.targets.emplace_back();
    t.target = target;
    const auto it =
        std::find_if(mine.begin(), mine.end(), [&](std::size_t i) { return points[i].interiorRmse <= target; });
    if (it != mine.end()) t.cheapest = *it;
    t.equalError = equalError(points, mine, o.backends.front(), target);
  }
  return a;
}

StageMs medianStages(const std::vector<realtime::RasterStats>& frames) {
  const auto stage = [&](double realtime::RasterStats::*member) {
    std::vector<double> v;
    for (const realtime::RasterStats& f : frames) v.push_back(f.*member);
    return median(std::move(v));
  };
  return {.vertex = stage(&realtime::RasterStats::vertexMs),
          .setup = stage(&realtime::RasterStats::setupMs),
          .raster = stage(&realtime::RasterStats::rasterMs),
          .shade = stage(&realtime::RasterStats::shadeMs),
          .frame = stage(&realtime::RasterStats::frameMs),
          .gpu = stage(&realtime::RasterStats::gpuMs)};
}

}  // namespace

SweepReport timeErrorSweep(const scene::Scene& scene, const SweepOptions& o, const std::filesystem::path& out) {
  std::filesystem::create_directories(out);
  const std::vector<int> tessellations = hasAnalyticShape(scene) ? o.tessellations : std::vector<int>{0};
  const std::size_t total = tessellations.size() * o.techniques.size() * o.lighting.size() * o.backends.size();
  std::size_t done = 0;
  SweepReport report;
  report.scene = scene.file.string(), report.frames = o.frames;

  for (scene::LightingModel model : o.lighting) {
    const std::string lighting = scene::lightingModelName(model);
    const scene::Scene s = scene::sceneForFrame(scene, o.width, o.height, model);
    const reference::ReferenceResult exact = reference::renderReference(s, {});
    report.references[lighting] = {exact.stats.frameMs, exact.image.width(), exact.image.height()};
    const compare::ComparedImage ref{exact.image, compare::Encoding::Linear, "exact"};
    for (const std::string& backend : o.backends)
      for (realtime::Shading technique : o.techniques)
        for (int tessellation : tessellations) {
          const std::string id = fmt::format("{}.{}.{}{}", realtime::shadingName(technique), lighting, backend,
                                             tessellation ? fmt::format(".t{}", tessellation) : "");
          realtime::RasterOptions options;
          options.shading = technique;
          options.segments = tessellation;
          try {
            const app::FrameRenderer frame = app::makeRenderer(s, options, backend);
            realtime::RasterResult r = frame({});  // warm-up: first-touch page faults, GL compilation
            std::vector<realtime::RasterStats> timed;
            for (int i = 0; i < o.frames; ++i) {
              r = frame(std::move(r.image));
              timed.push_back(r.stats);
            }
            const compare::ComparedImage test{r.image, compare::Encoding::Linear, id};
            const compare::ImagePair pair(ref, test);
            compare::CompareOptions co;
            co.ssim = false;
            const compare::Comparison c = compare::compareImages(pair, co);
            const compare::ErrorStats& interior = c.stats(compare::Mask::Interior);
            const SweepPoint& p = report.points.emplace_back(
                SweepPoint{.id = id,
                           .technique = std::string(realtime::shadingName(technique)),
                           .lighting = lighting,
                           .backend = backend,
                           .tessellation = tessellation,
                           .triangles = r.stats.triangles,
                           .drawn = r.stats.drawn,
                           .frames = o.frames,
                           .stages = medianStages(timed),
                           .interiorRmse = interior.rmse,
                           .interiorMax = interior.max,
                           .flipMean = c.metrics[int(compare::Mask::All)].flip->mean,
                           .silhouettePixels = c.metrics[int(compare::Mask::Silhouette)].pixels,
                           .pareto = false});
            if (o.progress)
              o.progress(++done, total,
                         fmt::format("{:<28} {:>9} tris {:9.3f} ms  RMSE {:.3g}", id, p.triangles, p.stages.frame,
                                     p.interiorRmse));
          } catch (const std::exception& e) {
            report.errors.push_back({id, e.what()});
            if (o.progress) o.progress(++done, total, fmt::format("{:<28} error: {}", id, e.what()));
          }
        }
  }
  for (scene::LightingModel model : o.lighting) {
    const std::string lighting = scene::lightingModelName(model);
    const bool any = std::any_of(report.points.begin(), report.points.end(), [&](const SweepPoint& p) {
      return p.lighting == lighting && std::isfinite(p.interiorRmse);
    });
    if (any) report.analysis[lighting] = analyse(report.points, lighting, o);
  }

  const nlohmann::json json = toJson(report);
  scene::writeTextAtomically(out / "bench.json", json.dump(2) + "\n");
  scene::writeTextAtomically(out / "bench.csv", csv(report));
  scene::writeTextAtomically(out / "index.html", web::page(web::Page::Bench, json));
  return report;
}

}  // namespace valo::studies
