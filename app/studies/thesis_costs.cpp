#include "app/studies/thesis_costs.hpp"

#include <algorithm>
#include <array>
#include <functional>

#include <fmt/format.h>

#include "app/studies/operation_count.hpp"
#include "app/studies/timed_frame.hpp"
#include "scene/frame_channels.hpp"

namespace valo::studies {
namespace {

using realtime::Shading;

// 30 frames per second.
constexpr double kBudgetMs = 1000.0 / 30;

scene::Scene sized(scene::Scene s, int width, int height) {
  s.camera.width = width, s.camera.height = height;
  return s;
}

std::size_t coveredPixels(const scene::Image& image) {
  const int a = image.channel(scene::channelName(scene::FrameChannel::A));
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += image.at(x, y, a) > 0;
  return n;
}

// The lighting equation's operations per evaluation under each model and light kind
// (operation_count.hpp).
nlohmann::json operationsPerEvaluation() {
  nlohmann::json j;
  for (const scene::LightingModel model : {scene::LightingModel::Phong, scene::LightingModel::BlinnPhong})
    for (const auto& [name, kind] :
         {std::pair{"directional", LightKind::Directional}, std::pair{"point", LightKind::Point}})
      j[scene::lightingModelName(model)][name] = toJson(countLighting(model, kind).operations);
  return j;
}

// The arithmetic of one evaluation under the scene's lights, each lit with its highlight on: the
// ambient term once, each light's terms once (operation_count.hpp's counts).
long operationsForLights(const scene::Scene& s) {
  const auto arithmetic = [&](LightKind kind) { return countLighting(s.lightingModel, kind).operations.arithmetic(); };
  constexpr long kAmbient = 3;  // k_a I_a
  long ops = kAmbient;
  for (const scene::Light& light : s.lights)
    ops +=
        arithmetic(std::holds_alternative<scene::DirectionalLight>(light) ? LightKind::Directional : LightKind::Point) -
        kAmbient;
  return ops;
}

// Blinn's claim: the half vector costs less per pixel than the reflection vector. Phong shading
// of the specular sphere at 1080p under each model; the per-pixel stage timed.
Claim blinnCost(const scene::Scene& shiny, const CostOptions& c) {
  const scene::Scene s = sized(shiny, 1920, 1080);
  std::vector<std::function<double()>> runs;
  std::vector<TimedFrame> frames;
  for (const scene::LightingModel model : {scene::LightingModel::Phong, scene::LightingModel::BlinnPhong}) {
    realtime::RasterOptions o;
    o.shading = Shading::Phong;
    o.lighting = model;
    frames.push_back(timedFrame(s, o, c.backend, true));
    runs.push_back(frames.back().run);
  }
  const auto times = alternatedTimes(runs, c.rounds);
  const RatioInterval r = medianRatio(times[1], times[0]);
  return {.claim = "Blinn-Phong costs less per pixel than Phong",
          .criterion =
              "Phong-shaded sphere at 1920x1080: Blinn-Phong's per-pixel time over Phong's, median ratio of "
              "alternated runs with its bootstrap 95 % interval below 1",
          .holds = true,
          .verdict = costsLess(r),
          .numbers = {{"backend", c.backend},
                      {"timed", c.backend == "soft" ? "shade stage" : "the draws (app/studies/timed_frame.hpp)"},
                      {"phong_ms", medianJson(medianInterval(times[0]))},
                      {"blinn_phong_ms", medianJson(medianInterval(times[1]))},
                      {"blinn_over_phong", ratioJson(r)},
                      {"operations_per_evaluation", operationsPerEvaluation()}},
          .measure = {"/blinn_over_phong/median_ratio", 1}};
}

// The thesis' claim that lighting per vertex costs less than lighting per pixel: Gouraud's frame
// over Phong's as the sphere's triangles and covered pixels grow. Its verdict is the thesis'
// scale's; the rows show where it changes.
Claim perVertexCost(const scene::Scene& shiny, const CostOptions& c) {
  nlohmann::json rows = nlohmann::json::array();
  // Finer tessellations where the scene has analytic shapes; a mesh is drawn as it is.
  const bool analytic = std::any_of(shiny.objects.begin(), shiny.objects.end(), [](const scene::Object& o) {
    return !std::holds_alternative<scene::MeshShape>(o.shape);
  });
  Verdict atThesisScale = Verdict::NotDistinguishable;
  for (const auto& [width, height] : {std::pair{shiny.camera.width, shiny.camera.height}, std::pair{1920, 1080}})
    for (const int segments : analytic ? std::vector<int>{0, 80, 320} : std::vector<int>{0}) {
      const scene::Scene s = sized(shiny, width, height);
      std::vector<TimedFrame> frames;
      std::vector<std::function<double()>> runs;
      for (const Shading technique : {Shading::Gouraud, Shading::Phong}) {
        realtime::RasterOptions o;
        o.shading = technique;
        o.segments = segments;  // 0: the scene's own
        frames.push_back(timedFrame(s, o, c.backend, false));
        runs.push_back(frames.back().run);
      }
      const realtime::RasterResult one = frames[1].render(scene::Image());
      const auto times = alternatedTimes(runs, c.rounds);
      const RatioInterval r = medianRatio(times[0], times[1]);
      if (segments == 0 && width == shiny.camera.width) atThesisScale = costsLess(r);
      // Lighting evaluations per covered pixel: Gouraud lights each vertex once, Phong each pixel.
      std::size_t vertices = 0;
      for (const scene::Object& o : s.objects) vertices += scene::objectMesh(o, segments).vertexCount();
      const std::size_t covered = coveredPixels(one.image);
      const double gouraudEvaluations = double(vertices) / double(std::max<std::size_t>(covered, 1));
      const long perEvaluation = operationsForLights(s);
      rows.push_back({{"size", fmt::format("{}x{}", width, height)},
                      {"triangles", one.stats.triangles},
                      {"vertices", vertices},
                      {"covered_pixels", covered},
                      {"lighting_evaluations_per_covered_pixel", {{"gouraud", gouraudEvaluations}, {"phong", 1}}},
                      {"lighting_operations_per_covered_pixel",
                       {{"gouraud", gouraudEvaluations * double(perEvaluation)}, {"phong", perEvaluation}}},
                      {"gouraud_ms", medianJson(medianInterval(times[0]))},
                      {"phong_ms", medianJson(medianInterval(times[1]))},
                      {"gouraud_over_phong", ratioJson(r)},
                      {"verdict", scene::nameOf(kVerdictNames, costsLess(r))}});
    }
  return {.claim = "lighting per vertex (Gouraud) costs less than per pixel (Phong)",
          .criterion =
              "Gouraud's frame time over Phong's, median ratio of alternated runs with its bootstrap 95 % "
              "interval below 1, at the thesis' scale (its size and tessellation); the rows give it as "
              "triangles and covered pixels grow",
          .holds = true,
          .verdict = atThesisScale,
          .numbers = {{"backend", c.backend}, {"rows", rows}},
          .measure = {"/rows/0/gouraud_over_phong/median_ratio", 1}};
}

// Whether each technique draws the sphere within 33 ms (30 fps), at the thesis' scale and at 1080p.
Claim realtimeBudget(const scene::Scene& shiny, const CostOptions& c) {
  nlohmann::json rows = nlohmann::json::array();
  bool any = false, all = true;
  for (const auto& [width, height] : {std::pair{shiny.camera.width, shiny.camera.height}, std::pair{1920, 1080}}) {
    const scene::Scene s = sized(shiny, width, height);
    std::vector<TimedFrame> frames;
    std::vector<std::function<double()>> runs;
    for (const Shading technique : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      realtime::RasterOptions o;
      o.shading = technique;
      frames.push_back(timedFrame(s, o, c.backend, false));
      runs.push_back(frames.back().run);
    }
    const auto times = alternatedTimes(runs, c.rounds);
    for (std::size_t t = 0; t < 3; ++t) {
      const RatioInterval m = medianInterval(times[t]);
      const Verdict v = withinBudget(m, kBudgetMs);
      any |= v == Verdict::Contradicts, all &= v == Verdict::Supports;
      rows.push_back(
          {{"size", fmt::format("{}x{}", width, height)},
           {"technique", realtime::shadingName(std::array{Shading::Flat, Shading::Gouraud, Shading::Phong}[t])},
           {"frame_ms", medianJson(m)},
           {"verdict", scene::nameOf(kVerdictNames, v)}});
    }
  }
  return {.claim = "every technique draws a frame within 33 ms (30 fps)",
          .criterion =
              "the median frame time's bootstrap 95 % interval below 33.3 ms for flat, Gouraud and Phong, at "
              "the thesis' scale and at 1920x1080",
          .holds = true,
          .verdict = any   ? Verdict::Contradicts
                     : all ? Verdict::Supports
                           : Verdict::NotDistinguishable,
          .numbers = {{"backend", c.backend}, {"budget_ms", kBudgetMs}, {"rows", rows}},
          .measure = {"/rows/2/frame_ms/median", kBudgetMs}};
}

}  // namespace

std::vector<Claim> thesisCosts(const scene::Scene& shiny, const CostOptions& options) {
  return {blinnCost(shiny, options), perVertexCost(shiny, options), realtimeBudget(shiny, options)};
}

}  // namespace valo::studies
