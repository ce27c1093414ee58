#include "app/studies/stress_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "app/realtime_backend.hpp"
#include "app/studies/stress_catalogue.hpp"
#include "reference/agreement.hpp"
#include "reference/reference.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::studies {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The process's peak resident set since the last reset, in MiB (Linux: VmHWM; writing 5 to
// clear_refs resets it, proc(5)). 0 where /proc cannot tell.
void resetPeakMemory() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peakMemoryMiB() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;  // kB
  return 0;
}

std::size_t nonFinite(const scene::Image& image) {
  return std::size_t(
      std::count_if(image.pixels().begin(), image.pixels().end(), [](float v) { return !std::isfinite(v); }));
}

double relativeError(double value, double reference) {
  const double e = std::abs(value - reference) / std::max(1.0, std::abs(reference));
  return std::isnan(e) ? INFINITY : e;
}

// The largest relative difference over every pixel and channel (coverage included).
double maxDifference(const scene::Image& a, const scene::Image& b) {
  if (a.width() != b.width() || a.height() != b.height() || a.channelCount() != b.channelCount()) return INFINITY;
  double worst = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i)
    worst = std::max(worst, relativeError(a.pixels()[i], b.pixels()[i]));
  return worst;
}

// JSON has no Inf or NaN: they are written as strings, so that no reader mistakes them for 0.
nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : v > 0 ? "inf" : "-inf";
}

// The lighting equation in float at each of the exact reference's hits, from the same position,
// normal and view ray: in render space (how valo's rasterizers evaluate) and in world space (what
// evaluating there would give, for comparison).
struct FloatEvaluation {
  double renderSpace = 0, worldSpace = 0;
  std::size_t nonFinite = 0, samples = 0, overBound = 0;
  double minNdotL = INFINITY, minNdotV = INFINITY;  // smallest positive values met
};

FloatEvaluation evaluateInFloat(const scene::Scene& s, const reference::Reference& exact, const scene::Image& image,
                                double bound) {
  const scene::Scene render = scene::eyeCentered(s);
  std::vector<scene::LightT<float>> renderLights, worldLights;
  for (const scene::Light& l : render.lights) renderLights.push_back(scene::lightCast<float>(l));
  for (const scene::Light& l : s.lights) worldLights.push_back(scene::lightCast<float>(l));
  const glm::vec3 ambient(s.ambient), worldEye(s.camera.position);
  FloatEvaluation f;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      if (!(image.at(x, y, 3) > 0)) continue;
      const std::optional<reference::Sample> sample = exact.probe(x + 0.5, y + 0.5);
      if (!sample) continue;
      ++f.samples;
      const scene::MaterialT<float> material = s.objects[sample->object].material.cast<float>();
      const glm::vec3 N(sample->normal);
      const glm::vec3 renderP(sample->position - s.camera.position), worldP(sample->position);
      const glm::dvec3 expected = sample->terms.total();
      const glm::vec3 inRender = scene::evaluateLighting<float>(s.lightingModel, material, ambient, renderLights,
                                                                renderP, N, glm::normalize(-renderP))
                                     .total();
      const glm::vec3 inWorld = scene::evaluateLighting<float>(s.lightingModel, material, ambient, worldLights, worldP,
                                                               N, glm::normalize(worldEye - worldP))
                                    .total();
      double worst = 0;
      for (int c = 0; c < 3; ++c) {
        f.nonFinite += !std::isfinite(inRender[c]);
        worst = std::max(worst, relativeError(inRender[c], expected[c]));
        f.worldSpace = std::max(f.worldSpace, relativeError(inWorld[c], expected[c]));
      }
      f.renderSpace = std::max(f.renderSpace, worst);
      f.overBound += worst > bound;
      const glm::dvec3 V = glm::normalize(s.camera.position - sample->position);
      if (const double NdotV = glm::dot(sample->normal, V); NdotV > 0) f.minNdotV = std::min(f.minNdotV, NdotV);
      for (const scene::Light& l : s.lights) {
        const double NdotL = std::visit(
            [&](const auto& light) {
              return glm::dot(sample->normal, scene::sampleLight(light, sample->position).toLight);
            },
            l);
        if (NdotL > 0) f.minNdotL = std::min(f.minNdotL, NdotL);
      }
    }
  return f;
}

// What a later case compares with when it must render as this one.
struct Frames {
  scene::Image exact;
  std::map<std::string, scene::Image> soft;  // by technique
};

class Runner {
 public:
  explicit Runner(const StressOptions& options) : options_(options) {}

  nlohmann::json run(const StressCase& c) {
    const auto start = Clock::now();
    resetPeakMemory();
    std::vector<std::string> failures;
    const auto check = [&](bool ok, const std::string& what) {
      if (!ok) failures.push_back(what);
    };
    StressBounds b = c.bounds;
    nlohmann::json out = {{"name", c.name}, {"category", c.category}, {"description", c.description}};
    Frames frames;
    const reference::Reference exact(c.scene, {});
    frames.exact = exact.render().image;
    if (b.specularGate) {
      reference::ReferenceOptions aov;
      aov.aov = true;
      const scene::Image terms = reference::renderReference(c.scene, aov).image;
      double specular = 0;
      for (const char* channel : {"specular.R", "specular.G", "specular.B"})
        for (int y = 0; y < terms.height(); ++y)
          for (int x = 0; x < terms.width(); ++x)
            specular = std::max(specular, double(terms.at(x, y, terms.channel(channel))));
      out["max_specular"] = specular;
      b.realtime += specular, b.floatEvaluation += specular;
    }
    out["bounds"] = {{"realtime", b.realtime},
                     {"unexplained_coverage", b.unexplainedCoverage},
                     {"float_evaluation", b.floatEvaluation},
                     {"invariance", b.invariance}};
    if (b.peakMiB > 0) out["bounds"]["peak_mib"] = b.peakMiB;
    if (b.outliers > 0) out["bounds"]["outliers"] = b.outliers, out["bounds"]["outlier_max"] = b.outlierMax;
    if (!c.invariantTo.empty()) out["invariant_to"] = c.invariantTo;

    std::size_t referenceNonFinite = nonFinite(frames.exact);
    // Ids need the AOV channels; the visibility cases render with them.
    const bool ids = c.visibilitySegments > 0;
    if (ids) {
      reference::ReferenceOptions aov;
      aov.aov = true;
      const scene::Image exactIds = reference::renderReference(c.scene, aov).image;
      aov.surface = reference::Surface::Phong, aov.segments = c.visibilitySegments;
      const reference::VisibilityDifference d =
          reference::visibilityDifference(exactIds, reference::renderReference(c.scene, aov).image);
      out["visibility"] = {{"tessellation", c.visibilitySegments}, {"exact_vs_tessellated", d.count}};
      check(d.count == 0,
            fmt::format("visibility: the exact reference and its {}-segment ray-cast see different objects at {} "
                        "pixels off any boundary (first {},{})",
                        c.visibilitySegments, d.count, d.x, d.y));
    }

    // Within the bound, or at most b.outliers values over it and within b.outlierMax.
    const auto within = [&](double max, std::size_t over, double bound) {
      return max <= bound || (over <= b.outliers && max <= b.outlierMax);
    };
    const FloatEvaluation f = evaluateInFloat(c.scene, exact, frames.exact, b.floatEvaluation);
    out["float_evaluation"] = {{"samples", f.samples},
                               {"max_error", number(f.renderSpace)},
                               {"over_bound", f.overBound},
                               {"world_space_max_error", number(f.worldSpace)},
                               {"non_finite", f.nonFinite}};
    if (std::isfinite(f.minNdotL)) out["min_n_dot_l"] = f.minNdotL;
    if (std::isfinite(f.minNdotV)) out["min_n_dot_v"] = f.minNdotV;
    check(f.nonFinite == 0, fmt::format("float evaluation: {} NaN/Inf", f.nonFinite));
    check(within(f.renderSpace, f.overBound, b.floatEvaluation),
          fmt::format("float evaluation: max error {:.3g} > {:.3g} ({} samples over)", f.renderSpace, b.floatEvaluation,
                      f.overBound));

    nlohmann::json realtimeOut = nlohmann::json::array();
    std::size_t triangles = 0;
    for (const realtime::Shading technique : c.techniques) {
      reference::ReferenceOptions ro;
      ro.surface = app::techniqueSurface(technique);
      ro.segments = c.segments;
      ro.aov = ids;
      const reference::Reference ray(c.scene, ro);
      const scene::Image rayImage = ray.render().image;
      referenceNonFinite += nonFinite(rayImage);
      for (const std::string& backend : options_.backends) {
        const std::string id = fmt::format("{}.{}", realtime::shadingName(technique), backend);
        nlohmann::json r = {{"technique", realtime::shadingName(technique)}, {"backend", backend}};
        try {
          realtime::RasterOptions o;
          o.shading = technique;
          o.segments = c.segments;
          o.aov = ids;
          const realtime::RasterResult frame = app::makeRenderer(c.scene, o, backend)({});
          triangles = std::max(triangles, frame.stats.triangles);
          reference::AgreementOptions ao;
          ao.budget = b.realtime;
          if (backend == scene::nameOf(app::kBackendNames, app::Backend::Gl))
            ao.edgeDistance = 2.0 / 256, ao.snappedInterpolation = true;  // tests/realtime/gl_test.cpp
          const reference::Agreement a = reference::measureAgreement(ray, rayImage, frame.image, ao);
          r.update({{"non_finite", a.nonFinite},
                    {"max_error", number(a.maxError)},
                    {"at", {a.maxX, a.maxY}},
                    {"mean_error", number(a.meanError)},
                    {"interior", a.interior},
                    {"over_bound", a.overBudget},
                    {"at_edges", a.atEdges},
                    {"coverage_differs", a.coverageDiffers},
                    {"unexplained_coverage", a.unexplainedCoverage}});
          check(a.nonFinite == 0, fmt::format("{}: {} NaN/Inf", id, a.nonFinite));
          check(within(a.maxError, a.overBudget, b.realtime),
                fmt::format("{}: max error {:.3g} at {},{} > {:.3g} ({} pixels over)", id, a.maxError, a.maxX, a.maxY,
                            b.realtime, a.overBudget));
          check(a.unexplainedCoverage <= b.unexplainedCoverage,
                fmt::format("{}: {} pixels covered differently away from silhouettes (first {},{})", id,
                            a.unexplainedCoverage, a.unexplainedX, a.unexplainedY));
          if (ids) {
            const reference::VisibilityDifference d = reference::visibilityDifference(rayImage, frame.image);
            r["visibility_differs"] = d.count;
            check(d.count == 0,
                  fmt::format("{}: sees other objects than the ray-cast at {} pixels off any boundary (first {},{})",
                              id, d.count, d.x, d.y));
          }
          if (backend == scene::nameOf(app::kBackendNames, app::Backend::Soft))
            frames.soft[realtime::shadingName(technique)] = frame.image;
        } catch (const std::exception& e) {
          r["error"] = e.what();
          failures.push_back(fmt::format("{}: cannot render: {}", id, e.what()));
        }
        realtimeOut.push_back(std::move(r));
      }
    }
    out["realtime"] = std::move(realtimeOut);
    out["triangles"] = triangles;
    out["reference_non_finite"] = referenceNonFinite;
    check(referenceNonFinite == 0, fmt::format("reference: {} NaN/Inf", referenceNonFinite));

    if (!c.invariantTo.empty()) {
      const auto base = done_.find(c.invariantTo);
      if (base == done_.end()) {
        failures.push_back("invariance: case " + c.invariantTo + " did not run first");
      } else {
        double worst = maxDifference(frames.exact, base->second.exact);
        nlohmann::json inv = {{"exact", number(worst)}};
        for (const auto& [technique, image] : frames.soft) {
          const auto it = base->second.soft.find(technique);
          const double d = it == base->second.soft.end() ? INFINITY : maxDifference(image, it->second);
          inv["soft." + technique] = number(d);
          worst = std::max(worst, d);
        }
        out["invariance"] = std::move(inv);
        check(worst <= b.invariance,
              fmt::format("invariance: differs from {} by {:.3g} > {:.3g}", c.invariantTo, worst, b.invariance));
      }
    }
    const double peak = peakMemoryMiB();
    out["peak_mib"] = peak;
    if (b.peakMiB > 0) check(peak <= b.peakMiB, fmt::format("peak memory {:.0f} MiB > {:.0f} MiB", peak, b.peakMiB));

    out["seconds"] = std::chrono::duration<double>(Clock::now() - start).count();
    out["failures"] = failures;
    out["passed"] = failures.empty();
    done_[c.name] = std::move(frames);
    return out;
  }

 private:
  const StressOptions& options_;
  std::map<std::string, Frames> done_;
};

// Per category, the case with the largest realtime max error, and the largest float-evaluation
// error: what the closing summary quotes.
nlohmann::json worstPerCategory(const nlohmann::json& cases) {
  nlohmann::json worst = nlohmann::json::object();
  const auto value = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : INFINITY; };
  for (const nlohmann::json& c : cases) {
    nlohmann::json& w = worst[c["category"].get<std::string>()];
    for (const nlohmann::json& r : c["realtime"]) {
      if (!r.contains("max_error")) continue;
      if (!w.contains("realtime") || value(r["max_error"]) > value(w["realtime"]["max_error"]))
        w["realtime"] = {{"case", c["name"]},
                         {"frame", r["technique"].get<std::string>() + "." + r["backend"].get<std::string>()},
                         {"max_error", r["max_error"]},
                         {"bound", c["bounds"]["realtime"]}};
    }
    const nlohmann::json& fe = c["float_evaluation"];
    if (!w.contains("float_evaluation") || value(fe["max_error"]) > value(w["float_evaluation"]["max_error"]))
      w["float_evaluation"] = {{"case", c["name"]},
                               {"max_error", fe["max_error"]},
                               {"world_space_max_error", fe["world_space_max_error"]},
                               {"bound", c["bounds"]["float_evaluation"]}};
  }
  return worst;
}

std::string text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.3g}", v.get<double>());
  return v.dump();
}

std::string markdown(const nlohmann::json& report) {
  std::ostringstream md;
  md << "# valo stress\n\n"
     << "Each case through the double reference, the realtime backends (" << text(report["backends"])
     << ") against the ray-cast of their technique, and a float evaluation of the reference's samples. Errors are "
        "|difference| relative to max(1, |reference|). See docs/stress.md.\n\n"
     << fmt::format("**{}**: {} of {} cases within their bounds.\n\n",
                    report["passed"].get<bool>() ? "passed" : "FAILED", report["cases_passed"].get<int>(),
                    report["cases"].size())
     << "| case | category | NaN/Inf | realtime max error (worst frame) | bound | float eval: render / world space | "
        "bound | "
        "invariance | peak MiB | s | status |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const nlohmann::json& c : report["cases"]) {
    std::size_t bad =
        c["reference_non_finite"].get<std::size_t>() + c["float_evaluation"]["non_finite"].get<std::size_t>();
    std::string worst = "–";
    double worstValue = -1;
    for (const nlohmann::json& r : c["realtime"]) {
      if (r.contains("error")) {
        worst = "error";
        continue;
      }
      bad += r["non_finite"].get<std::size_t>();
      const double v = r["max_error"].is_number() ? r["max_error"].get<double>() : INFINITY;
      if (v > worstValue && worst != "error")
        worstValue = v,
        worst = fmt::format("{} ({}.{})", text(r["max_error"]), text(r["technique"]), text(r["backend"]));
    }
    std::string invariance = "–";
    if (c.contains("invariance")) {
      double w = 0;
      for (const auto& [k, v] : c["invariance"].items()) w = std::max(w, v.is_number() ? v.get<double>() : INFINITY);
      invariance = fmt::format("{:.3g} vs {}", w, text(c["invariant_to"]));
    }
    md << fmt::format("| {} | {} | {} | {} | {} | {} / {} | {} | {} | {:.0f} | {:.1f} | {} |\n", text(c["name"]),
                      text(c["category"]), bad, worst, text(c["bounds"]["realtime"]),
                      text(c["float_evaluation"]["max_error"]), text(c["float_evaluation"]["world_space_max_error"]),
                      text(c["bounds"]["float_evaluation"]), invariance, c["peak_mib"].get<double>(),
                      c["seconds"].get<double>(), c["passed"].get<bool>() ? "ok" : "**FAIL**");
  }
  md << "\n## Cases\n\n";
  for (const nlohmann::json& c : report["cases"]) {
    md << fmt::format("- **{}**: {}.", text(c["name"]), text(c["description"]));
    if (c.contains("min_n_dot_l"))
      md << fmt::format(" Smallest positive N·L met: {:.3g}.", c["min_n_dot_l"].get<double>());
    if (c.contains("min_n_dot_v"))
      md << fmt::format(" Smallest positive N·V met: {:.3g}.", c["min_n_dot_v"].get<double>());
    if (c["triangles"].get<std::size_t>() > 0) md << fmt::format(" {} triangles.", c["triangles"].get<std::size_t>());
    for (const nlohmann::json& f : c["failures"]) md << "\n  - FAIL: " << f.get<std::string>();
    md << "\n";
  }
  md << "\n## Worst case per category\n\n| category | realtime: case, frame, max error / bound | float evaluation: "
        "case, max error / bound |\n"
        "|---|---|---|\n";
  for (const auto& [category, w] : report["worst"].items()) {
    const std::string rt =
        w.contains("realtime")
            ? fmt::format("{}, {}, {} / {}", text(w["realtime"]["case"]), text(w["realtime"]["frame"]),
                          text(w["realtime"]["max_error"]), text(w["realtime"]["bound"]))
            : "–";
    md << fmt::format("| {} | {} | {}, {} / {} |\n", category, rt, text(w["float_evaluation"]["case"]),
                      text(w["float_evaluation"]["max_error"]), text(w["float_evaluation"]["bound"]));
  }
  return md.str();
}

}  // namespace

nlohmann::json runStress(const fs::path& output, const StressOptions& options) {
  std::vector<StressCase> cases = stressCatalogue(output / "meshes", options.large);
  if (!options.only.empty()) {
    // A case that another is measured against runs too.
    std::vector<std::string> keep;
    for (const StressCase& c : cases)
      if (c.name == options.only || c.category == options.only) {
        keep.push_back(c.name);
        if (!c.invariantTo.empty()) keep.push_back(c.invariantTo);
      }
    if (keep.empty())
      throw scene::InputError(fmt::format("--only: no stress case or category is called '{}'", options.only));
    std::erase_if(cases,
                  [&](const StressCase& c) { return std::find(keep.begin(), keep.end(), c.name) == keep.end(); });
  }
  Runner runner(options);
  nlohmann::json report = {
      {"schema", "valo.stress/1"}, {"backends", options.backends}, {"cases", nlohmann::json::array()}};
  int passed = 0;
  for (const StressCase& c : cases) {
    nlohmann::json r = runner.run(c);
    passed += r["passed"].get<bool>();
    if (options.onCase) options.onCase(r);
    report["cases"].push_back(std::move(r));
  }
  report["cases_passed"] = passed;
  report["passed"] = passed == int(cases.size());
  report["worst"] = worstPerCategory(report["cases"]);
  scene::writeTextAtomically(output / "stress.json", report.dump(2) + "\n");
  scene::writeTextAtomically(output / "stress.md", markdown(report));
  return report;
}

}  // namespace valo::studies
