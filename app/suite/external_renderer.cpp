#include "app/suite/external_renderer.hpp"

#include <fmt/format.h>

#include "app/export/scene_export.hpp"
#include "app/suite/process.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace fs = std::filesystem;
namespace {

// Each "{name}" of a known placeholder replaced by its value; anything else kept as it is.
std::string fill(const std::string& arg, const std::map<std::string, std::string>& values) {
  std::string out;
  std::size_t i = 0;
  for (const Braced& b : bracedIn(arg)) {
    const auto v = values.find(b.name);
    out += arg.substr(i, b.open - i);
    out += v == values.end() ? arg.substr(b.open, b.close - b.open + 1) : v->second;
    i = b.close + 1;
  }
  return out + arg.substr(i);
}

std::string describeEnd(const ExternalRun& run, double timeout) {
  if (run.timedOut) return fmt::format("timed out after {:g} s and was killed", timeout);
  if (!run.exitCode) return fmt::format("was killed by signal {} ({})", run.signal, ::strsignal(run.signal));
  return fmt::format("exited with status {}", *run.exitCode);
}

}  // namespace

ExternalFrame renderExternal(const SuiteCase& c, const fs::path& dir, std::size_t maxPixels,
                             const std::function<void(const std::string&)>& explain) {
  const RealtimeConfig& r = c.realtime;
  const ExternalRenderer& renderer = *r.external;
  fs::remove_all(dir);
  fs::create_directories(dir / "work");
  const fs::path root = fs::absolute(dir);
  const exporter::ExportedFiles files =
      exporter::exportScene(c.scene->scene, root, {r.tessellation, r.width, r.height, r.lighting});
  std::map<std::string, std::string> values = {
      {"scene", fs::absolute(c.scene->file).string()},
      {"gltf", files.gltf.string()},
      {"camera", files.camera.string()},
      {"width", std::to_string(r.width)},
      {"height", std::to_string(r.height)},
      {"technique", realtime::shadingName(r.technique)},
      {"lighting", scene::lightingModelName(r.lighting)},
      {"interpolation", realtime::interpolationName(r.interpolation)},
      {"tessellation", std::to_string(r.tessellation)},
      {"case", c.realtimeId},
  };

  ExternalFrame frame;
  ExternalRun& run = frame.run;
  run.renderer = renderer.name;
  run.samples = renderer.samples;
  for (const scene::Object& object : c.scene->scene.objects)
    frame.triangles += std::uint64_t(scene::objectTriangles(object, r.tessellation));
  double seconds = 0;
  for (int sample = 0; sample < renderer.samples; ++sample) {
    const fs::path output = root / (renderer.samples > 1 ? fmt::format("output-{}.{}", sample, renderer.output)
                                                         : "output." + renderer.output);
    values["output"] = output.string();
    values["sample"] = std::to_string(sample);
    run.argv = {renderer.command[0]};
    for (std::size_t i = 1; i < renderer.command.size(); ++i) run.argv.push_back(fill(renderer.command[i], values));
    if (explain)
      explain(fmt::format("$ {}: (cd {} && {})", c.realtimeId, shellQuoted({(root / "work").string()}),
                          shellQuoted(run.argv)));

    const std::string who =
        renderer.samples > 1 ? fmt::format("renderer '{}' (sample {} of {})", renderer.name, sample, renderer.samples)
                             : fmt::format("renderer '{}'", renderer.name);
    ProcessResult result;
    try {
      result = runProcess(
          {run.argv, root / "work", renderer.env, renderer.timeoutSeconds, root / "stdout.txt", root / "stderr.txt"});
    } catch (const std::exception& e) {
      throw ExternalFailure(fmt::format("{}: {}", who, e.what()), run);
    }
    run.exitCode = result.exitCode;
    run.signal = result.signal;
    run.timedOut = result.timedOut;
    run.seconds = seconds += result.seconds;
    run.stderrTail = fileTail(root / "stderr.txt");
    const auto fail = [&](const std::string& why) {
      throw ExternalFailure(run.stderrTail.empty()
                                ? fmt::format("{} {}", who, why)
                                : fmt::format("{} {}; its stderr ends:\n{}", who, why, run.stderrTail),
                            run);
    };
    if (run.timedOut || run.exitCode != 0) fail(describeEnd(run, renderer.timeoutSeconds));
    if (!fs::exists(output)) fail(fmt::format("exited with status 0 but wrote nothing to {}", output.string()));
    compare::ComparedImage image;
    try {
      image = compare::loadComparedImage(output, maxPixels);
    } catch (const scene::InputError& e) {
      fail(fmt::format("wrote an image valo cannot use: {}", e.what()));
    }
    if (image.image.width() != r.width || image.image.height() != r.height)
      fail(fmt::format("wrote a {}x{} image; the case is {}x{}", image.image.width(), image.image.height(), r.width,
                       r.height));
    for (const char* channel : {"R", "G", "B"})
      if (image.image.channel(channel) < 0)
        fail(fmt::format("wrote {} without a {} channel (valo compares R, G, B and takes A as coverage)",
                         output.filename().string(), channel));
    image.label = renderer.samples > 1 ? fmt::format("{} ({}, sample {})", c.realtimeId, renderer.name, sample)
                                       : fmt::format("{} ({})", c.realtimeId, renderer.name);
    if (sample == 0) {
      frame.image = std::move(image);
      frame.file = output;
    } else {
      frame.samples.push_back(std::move(image));
    }
  }
  return frame;
}

}  // namespace valo::suite
