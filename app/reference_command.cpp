// valo reference SCENE -o ref.exr [--surface exact|flat|gouraud|phong] [--size WxH] [--aov] [--png F]
//                [--explain] [--repeat N --stats F] [--tessellation N] [--threads N]
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "app/output_paths.hpp"
#include "reference/reference.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"

namespace valo::app {

Command addReference(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string scene, output, surface = "exact", size, png, stats;
    bool aov = false, explain = false;
    int repeat = 1, tessellation = 0, threads = 0;
    VisibilityOverride visibility;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("reference", "Ray-cast the reference image of a scene (double precision)");
  sub->add_option("scene", o->scene, "Scene file")->required();
  sub->add_option("-o,--output", o->output, "Output EXR")->required();
  sub->add_option("--surface", o->surface, "exact | flat | gouraud | phong")
      ->check(oneOf(reference::kSurfaceNames))
      ->capture_default_str();
  sub->add_option("--size", o->size, "Image size WxH (overrides the scene's camera; the field of view is kept)");
  sub->add_flag("--aov", o->aov, "Also write Z, N.X N.Y N.Z, id and the ambient/diffuse/specular terms");
  sub->add_option("--png", o->png, "Also write a display PNG");
  sub->add_flag("--explain", o->explain, "Print which specializations and culling applied");
  sub->add_option("--repeat", o->repeat, "Render the frame N times (the BVH is built once)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--stats", o->stats, "Write the median time of each stage as JSON");
  sub->add_option("--tessellation", o->tessellation, "Segments around each analytic shape (flat/gouraud/phong)")
      ->check(CLI::Range(3, 1 << 16));
  sub->add_option("--threads", o->threads, "Worker threads (default: every core)")->check(CLI::Range(1, 1024));
  o->visibility.addTo(sub);
  return {sub, [o, &globals] {
            scene::Scene s = scene::loadScene(o->scene, scene::DataPath::fromEnvironment(globals.dataPath));
            checkOutputs(sceneInputs(o->scene, s),
                         {{"-o", o->output, ".exr"}, {"--png", o->png, ".png"}, {"--stats", o->stats, ".json"}});
            o->visibility.apply(s);
            const ImageSize size = parseSize(o->size);
            checkPixels(size, s.camera.width, s.camera.height, globals.maxPixels,
                        o->size.empty() ? o->scene : "--size " + o->size);
            checkTriangles(s, o->tessellation, o->surface != "exact", globals.maxTriangles,
                           o->tessellation ? fmt::format("--tessellation {}", o->tessellation) : o->scene);
            reference::ReferenceOptions options;
            options.surface = named(reference::kSurfaceNames, o->surface);
            options.width = size.width, options.height = size.height;
            options.aov = o->aov;
            options.segments = o->tessellation;
            options.threads = o->threads;

            const reference::Reference ref(s, options);
            StageTimes times;
            reference::ReferenceResult result;
            for (int i = 0; i < o->repeat; ++i) {
              result = ref.render(std::move(result.image));
              const reference::ReferenceStats& st = result.stats;
              times.add({{"hit", st.hitMs}, {"shade", st.shadeMs}, {"frame", st.frameMs}});
            }
            const reference::ReferenceStats& st = result.stats;
            scene::writeExr(result.image, o->output);
            if (!o->png.empty()) scene::writePng(result.image, o->png);
            if (!o->stats.empty()) {
              nlohmann::json j = {{"frames", o->repeat},
                                  {"width", result.image.width()},
                                  {"height", result.image.height()},
                                  {"surface", o->surface},
                                  {"build_ms", st.buildMs},
                                  {"setup_ms", st.setupMs},
                                  {"median_ms", times.medians()},
                                  {"rays", st.rays},
                                  {"hits", st.hits},
                                  {"leaks", st.leaks},
                                  {"hit_mrays_per_s", double(st.rays) / (times.median("hit") * 1e3)}};
              scene::writeTextAtomically(o->stats, j.dump(2) + "\n");
            }
            if (o->explain)
              for (const std::string& line : st.explain) fmt::print("  {}\n", line);
            fmt::print("valo reference: wrote {} ({}x{}, {} surface, {:.2f} ms per frame, {} leaks)\n", o->output,
                       result.image.width(), result.image.height(), o->surface, times.median("frame"), st.leaks);
            return int(kOk);
          }};
}

}  // namespace valo::app
