// valo demo: the default run on data/, into out/ (README's first command). Until the suite
// exists, it ray-casts every data/ scene (the exact surface, and the thesis' sphere as each
// shading technique sees it), rasterizes each with the realtime techniques, compares every
// shaded image with the exact reference (what the technique costs) and with the ray-cast of the
// same technique (whether it is implemented correctly), and says what it wrote.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "app/cli.hpp"
#include "compare/compare.hpp"
#include "compare/heatmap.hpp"
#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/image_io.hpp"
#include "scene/scene_file.hpp"
#include "scene/scene_info.hpp"

namespace valo::app {

Command addDemo(CLI::App& app, const GlobalOptions& globals) {
  struct Options {
    std::string data;
    std::string output = "out";
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("demo", "The default run on data/, into out/");
  sub->add_option("--data", o->data, "The data folder (default: ./data, else the source tree's)");
  sub->add_option("-o,--output", o->output, "Output folder")->capture_default_str();
  return {sub, [o, &globals] {
            namespace fs = std::filesystem;
            const auto start = std::chrono::steady_clock::now();
            fs::path data = o->data;
            if (data.empty()) data = fs::is_directory("data/scenes") ? fs::path("data") : fs::path(VALO_SOURCE_DIR) / "data";
            if (!fs::is_directory(data / "scenes"))
              throw scene::InputError(fmt::format("{}: no scenes/ folder in the data folder", data.string()));
            std::vector<fs::path> scenes;
            for (const auto& entry : fs::directory_iterator(data / "scenes"))
              if (entry.path().extension() == ".json") scenes.push_back(entry.path());
            std::sort(scenes.begin(), scenes.end());

            const fs::path out = o->output;
            fs::create_directories(out / "scenes");
            fs::create_directories(out / "reference");
            fs::create_directories(out / "raster");
            fs::create_directories(out / "compare");
            const scene::DataPath dataPath = scene::DataPath::fromEnvironment(globals.dataPath);
            std::string index = "# valo demo\n\n| scene | objects | triangles | image of | files | ms per frame | leaks |\n|---|---|---|---|---|---|---|\n";
            std::string comparisons =
                "\n## Realtime against reference\n\nAgainst **exact**: what the technique costs. Against the ray-cast of the "
                "**same technique** on the same mesh: implementation error (near float epsilon when correct).\n\n"
                "| scene | technique | against | interior RMSE | interior max | silhouette pixels | FLIP mean | heatmap |\n"
                "|---|---|---|---|---|---|---|---|\n";
            std::size_t images = 0;
            for (const fs::path& file : scenes) {
              const scene::Scene s = scene::loadScene(file, dataPath);
              const std::string name = file.stem().string();
              const nlohmann::json info = scene::sceneInfo(s);
              scene::writeTextAtomically(out / "scenes" / (name + ".json"), info.dump(2) + "\n");
              // The thesis' sphere under every technique's surface; other scenes exact only.
              std::vector<reference::Surface> surfaces = {reference::Surface::Exact};
              if (name.starts_with("thesis-sphere"))
                surfaces.insert(surfaces.end(), {reference::Surface::Flat, reference::Surface::Gouraud, reference::Surface::Phong});
              std::map<std::string, compare::ComparedImage> references;
              for (reference::Surface surface : surfaces) {
                reference::ReferenceOptions options;
                options.surface = surface;
                options.aov = true;
                const reference::ReferenceResult r = reference::renderReference(s, options);
                const std::string stem = fmt::format("{}.{}", name, reference::surfaceName(surface));
                scene::writeExr(r.image, out / "reference" / (stem + ".exr"));
                scene::writePng(r.image, out / "reference" / (stem + ".png"));
                references[reference::surfaceName(surface)] = {r.image, compare::Encoding::Linear, stem};
                images += 2;
                index += fmt::format("| {} | {} | {} | reference {} | [png](reference/{}.png) [exr](reference/{}.exr) | {:.1f} | {} |\n", name,
                                     s.objects.size(), info["triangles"].get<std::size_t>(), reference::surfaceName(surface), stem,
                                     stem, r.stats.frameMs, r.stats.leaks);
                fmt::print("  {:<28} {:<16} {:>5}x{:<5} {:8.1f} ms  {} leaks\n", name,
                           fmt::format("reference {}", reference::surfaceName(surface)),
                           r.image.width(), r.image.height(), r.stats.frameMs, r.stats.leaks);
              }
              // The realtime side: every technique on the thesis' sphere (its figures 1, 3, 7, 9, 10
              // and 12), Phong shading elsewhere.
              std::vector<realtime::Shading> shadings = {realtime::Shading::Phong};
              if (name.starts_with("thesis-sphere"))
                shadings = {realtime::Shading::Wireframe, realtime::Shading::Unlit, realtime::Shading::Flat,
                            realtime::Shading::Gouraud, realtime::Shading::Phong};
              for (realtime::Shading shading : shadings) {
                realtime::RasterOptions options;
                options.shading = shading;
                options.aov = true;
                const realtime::RasterResult r = realtime::rasterize(s, options);
                const std::string stem = fmt::format("{}.{}", name, realtime::shadingName(shading));
                scene::writeExr(r.image, out / "raster" / (stem + ".exr"));
                scene::writePng(r.image, out / "raster" / (stem + ".png"));
                images += 2;
                index += fmt::format("| {} | {} | {} | raster {} | [png](raster/{}.png) [exr](raster/{}.exr) | {:.1f} | |\n", name,
                                     s.objects.size(), info["triangles"].get<std::size_t>(), realtime::shadingName(shading), stem,
                                     stem, r.stats.frameMs);
                fmt::print("  {:<28} {:<16} {:>5}x{:<5} {:8.1f} ms\n", name, fmt::format("raster {}", realtime::shadingName(shading)),
                           r.image.width(), r.image.height(), r.stats.frameMs);
                if (shading == realtime::Shading::Wireframe || shading == realtime::Shading::Unlit) continue;
                const compare::ComparedImage test{r.image, compare::Encoding::Linear, stem};
                for (const char* against : {"exact", realtime::shadingName(shading)}) {
                  const auto ref = references.find(against);
                  if (ref == references.end()) continue;  // technique surfaces: the thesis' sphere only
                  const compare::ImagePair pair(ref->second, test);
                  const compare::Comparison c = compare::compareImages(pair, {});
                  const std::string base = fmt::format("{}.vs-{}", stem, against);
                  scene::writePng(compare::heatmap(pair, {}), out / "compare" / (base + ".png"), scene::PngValues::Display);
                  scene::writeTextAtomically(out / "compare" / (base + ".json"),
                                             compare::toJson(c, ref->second, test, pair).dump(2) + "\n");
                  const compare::ErrorStats& interior = c.stats[int(compare::Mask::Interior)][compare::kPooled];
                  comparisons += fmt::format("| {} | {} | {} | {:.3g} | {:.3g} | {} | {:.4f} | [png](compare/{}.png) [json](compare/{}.json) |\n",
                                             name, realtime::shadingName(shading), against, interior.rmse, interior.max,
                                             c.pixels[int(compare::Mask::Silhouette)],
                                             c.flipStats[int(compare::Mask::All)].mean, base, base);
                  images += 1;
                }
              }
            }
            scene::writeTextAtomically(out / "index.md", index + comparisons);
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            fmt::print("valo demo: {} scenes from {}, {} images in {:.1f} s\n", scenes.size(), data.string(), images, seconds);
            fmt::print("valo demo: look at {} (links to every image and the accuracy table), {}/reference/*.png, "
                       "{}/raster/*.png, {}/compare/*.png\n",
                       (out / "index.md").string(), out.string(), out.string(), out.string());
            return int(kOk);
          }};
}

}  // namespace valo::app
