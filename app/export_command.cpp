// valo export SCENE -o DIR [--tessellation N] [--size WxH]
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/export/scene_export.hpp"
#include "app/frame_options.hpp"
#include "app/output_paths.hpp"
#include "scene/scene_file.hpp"

namespace valo::app {

Command addExport(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string scene, output, size;
    int tessellation = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "export", "Write a scene as an external renderer loads it: DIR/scene.gltf, scene.bin and camera.json");
  sub->add_option("scene", o->scene, "Scene file")->required();
  sub->add_option("-o,--output", o->output, "Output folder")->required();
  sub->add_option("--tessellation", o->tessellation, "Segments around each analytic shape (overrides the scene)")
      ->check(CLI::Range(3, 1 << 16));
  sub->add_option("--size", o->size,
                  "Image size WxH in camera.json (overrides the scene's camera; the field of view is kept)");
  return {sub, [o, &globals] {
            const scene::Scene s = scene::loadScene(o->scene, scene::DataPath::fromEnvironment(globals.dataPath));
            const std::filesystem::path dir(o->output);
            checkOutputs(sceneInputs(o->scene, s), {{"-o", dir / "scene.gltf", ".gltf"},
                                                    {"-o", dir / "scene.bin", ".bin"},
                                                    {"-o", dir / "camera.json", ".json"}});
            const ImageSize size = parseSize(o->size);
            checkTriangles(s, o->tessellation, true, globals.maxTriangles,
                           o->tessellation ? fmt::format("--tessellation {}", o->tessellation) : o->scene);
            const auto files = exporter::exportScene(
                s, dir,
                {.segments = o->tessellation, .width = size.width, .height = size.height, .lighting = std::nullopt});
            long long triangles = 0;
            for (const scene::Object& object : s.objects) triangles += scene::objectTriangles(object, o->tessellation);
            fmt::print("valo export: wrote {}, {} and {} ({} objects, {} triangles, {} lights)\n", files.gltf.string(),
                       files.bin.string(), files.camera.string(), s.objects.size(), triangles, s.lights.size());
            return int(kOk);
          }};
}

}  // namespace valo::app
