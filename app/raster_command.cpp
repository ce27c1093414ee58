// valo raster SCENE -o out.exr --shading flat|gouraud|phong|unlit|wireframe [--backend soft|gl|vulkan]
//             [--lighting phong|blinn-phong] [--tessellation N] [--interpolation perspective|screen]
//             [--size WxH] [--aov] [--png F] [--explain] [--repeat N --stats F] [--threads N]
//             [--shader-lighting FILE.glsl]

#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "app/output_paths.hpp"
#include "app/realtime_backend.hpp"
#include "realtime/rasterizer.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"

namespace valo::app {

Command addRaster(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string scene, output, shading, backend = "soft", lighting, interpolation = "perspective", size, png, stats;
    std::string shaderLighting;
    bool aov = false, explain = false;
    int repeat = 1, tessellation = 0, threads = 0;
    VisibilityOverride visibility;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("raster", "Rasterize a scene with a realtime shading technique");
  sub->add_option("scene", o->scene, "Scene file")->required();
  sub->add_option("-o,--output", o->output, "Output EXR")->required();
  sub->add_option("--shading", o->shading, "flat | gouraud | phong | unlit | wireframe")
      ->check(oneOf(realtime::kShadingNames))
      ->required();
  sub->add_option("--backend", o->backend, "soft | gl | vulkan")->check(oneOf(kBackendNames))->capture_default_str();
  sub->add_option(
      "--shader-lighting", o->shaderLighting,
      "GLSL file that replaces valo's lighting function in the gl and vulkan backends (docs/external-renderers.md)");
  sub->add_option("--lighting", o->lighting, "phong | blinn-phong (overrides the scene)")
      ->check(oneOf(scene::kLightingModelNames));
  sub->add_option("--tessellation", o->tessellation, "Segments around each analytic shape")
      ->check(CLI::Range(3, 1 << 16));
  sub->add_option("--interpolation", o->interpolation, "perspective | screen")
      ->check(oneOf(realtime::kInterpolationNames))
      ->capture_default_str();
  sub->add_option("--size", o->size, "Image size WxH (the field of view is kept)");
  sub->add_flag("--aov", o->aov, "Also write Z, N.X N.Y N.Z, id and the ambient/diffuse/specular terms");
  sub->add_option("--png", o->png, "Also write a display PNG");
  sub->add_flag("--explain", o->explain, "Print which specializations and culling applied");
  sub->add_option("--repeat", o->repeat, "Render the frame N times (tessellation is done once)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--stats", o->stats, "Write the median time of each stage as JSON");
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
            checkTriangles(s, o->tessellation, true, globals.maxTriangles,
                           o->tessellation ? fmt::format("--tessellation {}", o->tessellation) : o->scene);
            realtime::RasterOptions options;
            options.shading = named(realtime::kShadingNames, o->shading);
            if (!o->lighting.empty()) options.lighting = named(scene::kLightingModelNames, o->lighting);
            options.interpolation = named(realtime::kInterpolationNames, o->interpolation);
            options.segments = o->tessellation;
            options.width = size.width, options.height = size.height;
            options.aov = o->aov;
            options.threads = o->threads;
            if (!o->shaderLighting.empty())
              readShaderLighting(o->shaderLighting, o->backend, "--shader-lighting", options);

            // One frame of the chosen backend; the software one reuses the previous image's memory.
            const FrameRenderer renderFrame = makeRenderer(s, options, o->backend);
            StageTimes times;
            realtime::RasterResult result;
            for (int i = 0; i < o->repeat; ++i) {
              result = renderFrame(std::move(result.image));
              times.add(result.stats);
            }
            const realtime::RasterStats& st = result.stats;
            scene::writeExr(result.image, o->output);
            if (!o->png.empty()) scene::writePng(result.image, o->png);
            if (!o->stats.empty()) {
              const nlohmann::json j = {{"frames", o->repeat},
                                        {"width", result.image.width()},
                                        {"height", result.image.height()},
                                        {"shading", o->shading},
                                        {"backend", o->backend},
                                        {"median_ms", times.medians()},
                                        {"triangles", st.triangles},
                                        {"drawn", st.drawn},
                                        {"back_culled", st.backCulled},
                                        {"clipped", st.clipped}};
              scene::writeTextAtomically(o->stats, j.dump(2) + "\n");
            }
            if (o->explain)
              for (const std::string& line : st.explain) fmt::print("  {}\n", line);
            fmt::print("valo raster: wrote {} ({}x{}, {} shading, {:.2f} ms per frame, {} triangles drawn)\n",
                       o->output, result.image.width(), result.image.height(), o->shading, times.median("frame"),
                       st.drawn);
            return int(kOk);
          }};
}

}  // namespace valo::app
