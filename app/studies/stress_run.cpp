#include "app/studies/stress_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "app/realtime_backend.hpp"
#include "app/studies/stress_catalogue.hpp"
#include "app/studies/stress_report.hpp"
#include "reference/agreement.hpp"
#include "reference/reference.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/frame_channels.hpp"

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

// The float evaluation of the case's samples (stress_report.hpp), with the smallest positive N.L
// and N.V the exact reference met there.
struct FloatSamples {
  FloatEvaluation evaluation;
  double minNdotL = INFINITY, minNdotV = INFINITY;
};

FloatSamples evaluateInFloat(const scene::Scene& s, const reference::Reference& exact, const scene::Image& image,
                             double bound) {
  const scene::Scene render = scene::eyeCentered(s);
  std::vector<scene::LightT<float>> renderLights, worldLights;
  for (const scene::Light& l : render.lights) renderLights.push_back(scene::lightCast<float>(l));
  for (const scene::Light& l : s.lights) worldLights.push_back(scene::lightCast<float>(l));
  const glm::vec3 ambient(s.ambient), worldEye(s.camera.position);
  FloatSamples f;
  FloatEvaluation& e = f.evaluation;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) {
      if (!(image.at(x, y, offset(scene::FrameChannel::A)) > 0)) continue;
      const std::optional<reference::Sample> sample = exact.probe(x + 0.5, y + 0.5);
      if (!sample) continue;
      ++e.samples;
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
        e.nonFinite += !std::isfinite(inRender[c]);
        worst = std::max(worst, relativeError(inRender[c], expected[c]));
        e.worldSpaceMaxError = std::max(e.worldSpaceMaxError, relativeError(inWorld[c], expected[c]));
      }
      e.maxError = std::max(e.maxError, worst);
      e.overBound += worst > bound;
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

  StressCaseReport run(const StressCase& c) {
    const auto start = Clock::now();
    resetPeakMemory();
    StressCaseReport out;
    out.name = c.name, out.category = c.category, out.description = c.description, out.bounds = c.bounds;
    out.invariantTo = c.invariantTo;
    const auto check = [&](bool ok, const std::string& what) {
      if (!ok) out.failures.push_back(what);
    };
    StressBounds& b = out.bounds;
    Frames frames;
    const reference::Reference exact(c.scene, {});
    frames.exact = exact.render().image;
    if (b.specularGate) {
      out.maxSpecular = maxSpecular(c.scene);
      b.realtime += *out.maxSpecular, b.floatEvaluation += *out.maxSpecular;
    }
    out.referenceNonFinite = nonFinite(frames.exact);
    // Ids need the AOV channels; the visibility cases render with them.
    const bool ids = c.visibilitySegments > 0;
    if (ids) {
      reference::ReferenceOptions aov;
      aov.aov = true;
      const scene::Image exactIds = reference::renderReference(c.scene, aov).image;
      aov.surface = reference::Surface::Phong, aov.segments = c.visibilitySegments;
      const reference::VisibilityDifference d =
          reference::visibilityDifference(exactIds, reference::renderReference(c.scene, aov).image);
      out.visibility = {c.visibilitySegments, d.count};
      check(d.count == 0,
            fmt::format("visibility: the exact reference and its {}-segment ray-cast see different objects at {} "
                        "pixels off any boundary (first {},{})",
                        c.visibilitySegments, d.count, d.x, d.y));
    }

    // Within the bound, or at most b.outliers values over it and within b.outlierMax.
    const auto within = [&](double max, std::size_t over, double bound, std::size_t outliers) {
      return max <= bound || (over <= outliers && max <= b.outlierMax);
    };
    const FloatSamples f = evaluateInFloat(c.scene, exact, frames.exact, b.floatEvaluation);
    const FloatEvaluation& fe = out.floatEvaluation = f.evaluation;
    if (std::isfinite(f.minNdotL)) out.minNdotL = f.minNdotL;
    if (std::isfinite(f.minNdotV)) out.minNdotV = f.minNdotV;
    check(fe.nonFinite == 0, fmt::format("float evaluation: {} NaN/Inf", fe.nonFinite));
    check(within(fe.maxError, fe.overBound, b.floatEvaluation, b.outliers),
          fmt::format("float evaluation: max error {:.3g} > {:.3g} ({} samples over)", fe.maxError, b.floatEvaluation,
                      fe.overBound));

    for (const realtime::Shading technique : c.techniques) {
      reference::ReferenceOptions ro;
      ro.surface = app::techniqueSurface(technique);
      ro.segments = c.segments;
      ro.aov = ids;
      const reference::Reference ray(c.scene, ro);
      const scene::Image rayImage = ray.render().image;
      out.referenceNonFinite += nonFinite(rayImage);
      for (const std::string& backend : options_.backends) {
        StressFrame& r = out.realtime.emplace_back();
        r.technique = realtime::shadingName(technique), r.backend = backend;
        const std::string id = r.technique + "." + backend;
        try {
          realtime::RasterOptions o;
          o.shading = technique;
          o.segments = c.segments;
          o.aov = ids;
          const realtime::RasterResult frame = app::makeRenderer(c.scene, o, backend)({});
          out.triangles = std::max(out.triangles, frame.stats.triangles);
          reference::AgreementOptions ao;
          ao.budget = b.realtime;
          const bool driver = backend != scene::nameOf(app::kBackendNames, app::Backend::Soft);
          if (driver)  // a driver's snapping: tests/realtime/gl_test.cpp
            ao.edgeDistance = 2.0 / 256, ao.snappedInterpolation = true;
          const reference::Agreement a = reference::measureAgreement(ray, rayImage, frame.image, ao);
          r.nonFinite = a.nonFinite, r.maxError = a.maxError, r.maxX = a.maxX, r.maxY = a.maxY;
          r.meanError = a.meanError, r.interior = a.interior, r.overBound = a.overBudget, r.atEdges = a.atEdges;
          r.coverageDiffers = a.coverageDiffers, r.unexplainedCoverage = a.unexplainedCoverage;
          check(a.nonFinite == 0, fmt::format("{}: {} NaN/Inf", id, a.nonFinite));
          check(within(a.maxError, a.overBudget, b.realtime, b.outliers + (driver ? b.driverOutliers : 0)),
                fmt::format("{}: max error {:.3g} at {},{} > {:.3g} ({} pixels over)", id, a.maxError, a.maxX, a.maxY,
                            b.realtime, a.overBudget));
          check(a.unexplainedCoverage <= b.unexplainedCoverage,
                fmt::format("{}: {} pixels covered differently away from silhouettes (first {},{})", id,
                            a.unexplainedCoverage, a.unexplainedX, a.unexplainedY));
          if (ids) {
            const reference::VisibilityDifference d = reference::visibilityDifference(rayImage, frame.image);
            r.visibilityDiffers = d.count;
            check(d.count == 0,
                  fmt::format("{}: sees other objects than the ray-cast at {} pixels off any boundary (first {},{})",
                              id, d.count, d.x, d.y));
          }
          if (backend == scene::nameOf(app::kBackendNames, app::Backend::Soft)) frames.soft[r.technique] = frame.image;
        } catch (const std::exception& e) {
          r.error = e.what();
          out.failures.push_back(fmt::format("{}: cannot render: {}", id, e.what()));
        }
      }
    }
    check(out.referenceNonFinite == 0, fmt::format("reference: {} NaN/Inf", out.referenceNonFinite));

    if (!c.invariantTo.empty()) measureInvariance(c.invariantTo, frames, out);
    out.peakMiB = peakMemoryMiB();
    if (b.peakMiB > 0)
      check(out.peakMiB <= b.peakMiB, fmt::format("peak memory {:.0f} MiB > {:.0f} MiB", out.peakMiB, b.peakMiB));
    out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    done_[c.name] = std::move(frames);
    return out;
  }

 private:
  // The exact reference's largest specular term, from its AOV channels.
  static double maxSpecular(const scene::Scene& s) {
    reference::ReferenceOptions aov;
    aov.aov = true;
    const scene::Image terms = reference::renderReference(s, aov).image;
    double specular = 0;
    for (const scene::FrameChannel channel :
         {scene::FrameChannel::SpecularR, scene::FrameChannel::SpecularG, scene::FrameChannel::SpecularB})
      for (int y = 0; y < terms.height(); ++y)
        for (int x = 0; x < terms.width(); ++x)
          specular = std::max(specular, double(terms.at(x, y, terms.channel(scene::channelName(channel)))));
    return specular;
  }

  // The exact frame and each software frame against the same frame of `base`, which ran before.
  void measureInvariance(const std::string& base, const Frames& frames, StressCaseReport& out) const {
    const auto it = done_.find(base);
    if (it == done_.end()) {
      out.failures.push_back("invariance: case " + base + " did not run first");
      return;
    }
    out.invariance.emplace_back("exact", maxDifference(frames.exact, it->second.exact));
    for (const auto& [technique, image] : frames.soft) {
      const auto same = it->second.soft.find(technique);
      out.invariance.emplace_back("soft." + technique,
                                  same == it->second.soft.end() ? INFINITY : maxDifference(image, same->second));
    }
    const double worst = out.worstInvariance();
    if (!(worst <= out.bounds.invariance))
      out.failures.push_back(
          fmt::format("invariance: differs from {} by {:.3g} > {:.3g}", base, worst, out.bounds.invariance));
  }

  const StressOptions& options_;
  std::map<std::string, Frames> done_;
};

}  // namespace

StressReport runStress(const fs::path& output, const StressOptions& options) {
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
  StressReport report;
  report.backends = options.backends;
  for (const StressCase& c : cases) {
    report.cases.push_back(runner.run(c));
    if (options.onCase) options.onCase(report.cases.back());
  }
  scene::writeTextAtomically(output / "stress.json", toJson(report).dump(2) + "\n");
  scene::writeTextAtomically(output / "stress.md", markdown(report));
  return report;
}

}  // namespace valo::studies
