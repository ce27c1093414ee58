// valo scene-info SCENE [--json] [--tessellation N]
#include <fmt/format.h>

#include "app/cli.hpp"
#include "app/frame_options.hpp"
#include "scene/scene_file.hpp"
#include "scene/scene_info.hpp"

namespace valo::app {

Command addSceneInfo(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string scene;
    bool json = false;
    int tessellation = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("scene-info", "What a scene holds, after tessellation");
  sub->add_option("scene", o->scene, "Scene file")->required();
  sub->add_flag("--json", o->json, "Print JSON instead of text");
  sub->add_option("--tessellation", o->tessellation, "Segments around each analytic shape (overrides the scene)")
      ->check(CLI::Range(3, 1 << 16));
  return {sub, [o, &globals] {
            const scene::Scene s = scene::loadScene(o->scene, scene::DataPath::fromEnvironment(globals.dataPath));
            checkTriangles(s, o->tessellation, true, globals.maxTriangles,
                           o->tessellation ? fmt::format("--tessellation {}", o->tessellation) : o->scene);
            const nlohmann::json info = scene::sceneInfo(s, o->tessellation);
            fmt::print("{}", o->json ? info.dump(2) + "\n" : scene::sceneInfoText(info));
            return int(kOk);
          }};
}

}  // namespace valo::app
