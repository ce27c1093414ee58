// valo compare REF TEST [--heatmap F] [--signed F] [--strip F] [--json F] [--gate EXPR]
//              [--mask M] [--flip-exposures START:STOP] [--flip auto|ldr|hdr] [--ppd N]
//              [--threshold T]... [--colormap NAME] [--scale linear|log] [--heatmap-max V] [--frame F]...
#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>
#include <tbb/task_group.h>

#include "app/cli.hpp"
#include "app/output_paths.hpp"
#include "compare/compare.hpp"
#include "compare/heatmap.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/image_draw.hpp"
#include "scene/image_io.hpp"

namespace valo::app {
namespace {

std::pair<double, double> parseExposures(const std::string& text) {
  const auto colon = text.find(':');
  double a = 0, b = 0;
  const char* s = text.data();
  const bool ok = colon != std::string::npos && std::from_chars(s, s + colon, a).ptr == s + colon &&
                  std::from_chars(s + colon + 1, s + text.size(), b).ptr == s + text.size() && std::isfinite(a) &&
                  std::isfinite(b) && a <= b;
  if (!ok)
    throw scene::InputError(fmt::format("--flip-exposures: expected START:STOP with START <= STOP (got '{}')", text));
  return {a, b};
}

std::string value(double v) { return fmt::format("{:.4g}", v); }

}  // namespace

Command addCompare(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string ref, test, heatmap, signedMap, strip, json, gate, mask = "all", flipExposures, flipMode = "auto";
    std::string colormap = "magma", scale = "linear";
    double ppd = compare::FlipOptions{}.pixelsPerDegree, heatmapMax = 0;
    std::vector<double> thresholds = {0.01};
    std::vector<std::string> frames;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("compare", "Compare a test image against a reference: metrics, heatmaps, gates");
  sub->add_option("ref", o->ref, "Reference image (EXR, PNG, HDR, TIFF, ...)")->required();
  sub->add_option("test", o->test, "Test image, the same size and channels")->required();
  sub->add_option("--heatmap", o->heatmap, "Write the |error| heatmap PNG, with its colour bar");
  sub->add_option("--signed", o->signedMap, "Write the signed luminance error PNG (blue: test darker, red: brighter)");
  sub->add_option("--strip", o->strip, "Write reference | test | heatmap side by side (PNG)");
  sub->add_option("--frame", o->frames,
                  "Another frame of a stochastic renderer, beside TEST, for bias(α) gate terms (repeatable)");
  sub->add_option("--json", o->json, "Write every metric of every mask as JSON (schema valo.compare/1)");
  sub->add_option("--gate", o->gate, "Pass/fail terms, e.g. interior.max<2e-4,flip.mean<0.05 (exit 1 on failure)");
  sub->add_option("--mask", o->mask, "The mask the summary and maps show")
      ->check(oneOf(compare::kMaskNames))
      ->capture_default_str();
  sub->add_option("--flip", o->flipMode, "FLIP variant: auto (LDR for display images, else HDR), ldr or hdr")
      ->check(oneOf(compare::kFlipModeNames))
      ->capture_default_str();
  sub->add_option("--flip-exposures", o->flipExposures,
                  "HDR-FLIP exposure range START:STOP in stops (default automatic)");
  sub->add_option("--ppd", o->ppd, "FLIP's pixels per degree")->check(CLI::Range(1.0, 1000.0))->capture_default_str();
  sub->add_option("--threshold", o->thresholds, "Count pixels with |error| above T (repeatable)")
      ->check(nonNegativeValidator())
      ->capture_default_str();
  sub->add_option("--colormap", o->colormap, "Heatmap colormap")
      ->check(CLI::IsMember(scene::kColormapNames))
      ->capture_default_str();
  sub->add_option("--scale", o->scale, "Heatmap scale")->check(oneOf(compare::kHeatScaleNames))->capture_default_str();
  sub->add_option("--heatmap-max", o->heatmapMax, "Top of the heatmap scale (default: the largest error)")
      ->check(positiveValidator());
  return {sub, [o, sub, &globals] {
            // --gate '' is a gate with no terms, an error, not a gate that passes.
            const std::vector<compare::GateTerm> gate =
                sub->count("--gate") == 0 ? std::vector<compare::GateTerm>{} : compare::parseGate(o->gate);
            compare::CompareOptions options;
            options.thresholds = o->thresholds;
            compare::requestFor(gate, options);
            options.flipOptions.pixelsPerDegree = o->ppd;
            options.flipOptions.mode = named(compare::kFlipModeNames, o->flipMode);
            if (!o->flipExposures.empty()) options.flipOptions.exposures = parseExposures(o->flipExposures);

            checkOutputs({{"ref", o->ref}, {"test", o->test}}, {{"--heatmap", o->heatmap, ".png"},
                                                                {"--signed", o->signedMap, ".png"},
                                                                {"--strip", o->strip, ".png"},
                                                                {"--json", o->json, ".json"}});
            auto [ref, test] = compare::loadComparedImages(o->ref, o->test, globals.maxPixels);
            const compare::ImagePair pair(ref, test);
            const auto derived = [&](const std::string& option, const std::string& file, std::size_t pixels) {
              if (!file.empty() && pixels > globals.maxPixels)
                throw scene::InputError(
                    fmt::format("{} {}: the map of a {}x{} pair is {} pixels, more than --max-pixels {}", option, file,
                                pair.width(), pair.height(), pixels, globals.maxPixels));
            };
            derived("--heatmap", o->heatmap, compare::mapPixels(pair.width(), pair.height()));
            derived("--signed", o->signedMap, compare::mapPixels(pair.width(), pair.height()));
            derived("--strip", o->strip, compare::stripPixels(pair.width(), pair.height()));
            // A stochastic renderer's frames: the bias(α) tests, while the files' pixels are here.
            std::vector<compare::BiasStats> bias;
            if (!options.biasAlphas.empty()) {
              if (o->frames.empty())
                throw scene::InputError(
                    "--gate: a bias(α) term needs the renderer's other frames: --frame FILE "
                    "(at least one beside TEST)");
              std::vector<compare::ComparedImage> frames = {test};
              for (const std::string& f : o->frames) frames.push_back(compare::loadComparedImage(f, globals.maxPixels));
              for (double alpha : options.biasAlphas) bias.push_back(compare::biasTest(ref, frames, alpha));
            }
            // The pair holds what is compared; the files' pixels are not needed again (their
            // memory goes to the maps below).
            scene::Image::Pixels().swap(ref.image.pixels());
            scene::Image::Pixels().swap(test.image.pixels());
            compare::HeatmapOptions heat;
            heat.colormap = o->colormap;
            heat.scale = named(compare::kHeatScaleNames, o->scale);
            heat.max = o->heatmapMax;
            // The maps need only the pair: they are drawn and written while the metrics run
            // (a PNG's zlib stream is encoded on one thread; the metrics take the other cores).
            tbb::task_group maps;
            maps.run([&] {
              if (!o->heatmap.empty() || !o->strip.empty()) {
                const scene::Image map = compare::heatmap(pair, heat);
                if (!o->heatmap.empty()) scene::writePng(map, o->heatmap, scene::PngValues::Display);
                if (!o->strip.empty())
                  scene::writePng(compare::strip(pair, map, fmt::format("|error| ({})", o->colormap)), o->strip,
                                  scene::PngValues::Display);
              }
              if (!o->signedMap.empty())
                scene::writePng(compare::signedMap(pair, heat), o->signedMap, scene::PngValues::Display);
            });
            compare::Comparison comparison = compare::compareImages(pair, options);
            comparison.metrics[int(compare::Mask::All)].bias = std::move(bias);
            maps.wait();
            const std::vector<compare::GateResult> results = compare::evaluateGate(gate, comparison.metrics);
            const bool pass = std::all_of(results.begin(), results.end(), [](const auto& r) { return r.pass; });
            if (!o->json.empty())
              scene::writeTextAtomically(o->json, compare::toJson(comparison, ref, test, pair, results).dump(2) + "\n");

            fmt::print("valo compare: {} vs {} ({}x{}; {})\n", o->ref, o->test, pair.width(), pair.height(),
                       compare::coverageNote(pair));
            for (const std::string& w : compare::warnings(ref, test)) fmt::print("  warning: {}\n", w);
            if (const auto& f = comparison.flip) {
              fmt::print("  FLIP: {}", f->hdr ? "HDR" : "LDR");
              if (f->hdr)
                fmt::print(", exposures {:.4g}:{:.4g} ({}) from {}", f->startExposure, f->stopExposure,
                           f->exposureCount, f->exposureSource);
              fmt::print(", {:.2f} pixels per degree\n", f->pixelsPerDegree);
            }
            fmt::print("  {:<11}{:>9} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8}\n", "mask", "pixels", "mae", "rmse", "max",
                       "psnr", "ssim", "flip");
            for (compare::Mask mask : compare::kMasks) {
              if (o->mask != "all" && o->mask != compare::maskName(mask)) continue;
              const compare::MaskMetrics& m = comparison.metrics[int(mask)];
              const compare::ErrorStats& e = m.channels[compare::kPooled];
              fmt::print("  {:<11}{:>9} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8}\n", compare::maskName(mask), m.pixels,
                         value(e.mae), value(e.rmse), value(e.max), value(e.psnr), value(m.ssim.mean),
                         m.flip ? value(m.flip->mean) : "-");
            }
            for (const compare::GateResult& r : results)
              fmt::print("  gate {}: {}{}\n", r.term,
                         r.warning() ? "warning"
                         : r.pass    ? "pass"
                                     : "FAIL",
                         r.reason.empty() ? "" : fmt::format(" ({})", r.reason));
            return pass ? int(kOk) : int(kGateFailed);
          }};
}

}  // namespace valo::app
