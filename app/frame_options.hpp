#pragma once
// Options shared by the subcommands that render frames (reference, raster): the image size, the
// repeat count and the stage-time statistics.

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "app/realtime_backend.hpp"
#include "realtime/raster_options.hpp"
#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/scene.hpp"

namespace valo::app {

struct ImageSize {
  int width = 0, height = 0;  // 0: the scene camera's
};

// A decimal integer in min..max, digits only, with overflow checks (sscanf's %d wraps
// 4294967328 to 32); nothing when it is not one.
inline std::optional<int> parseInteger(std::string_view digits, int min, int max) {
  int value = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || digits.front() == '-' || ec != std::errc() || end != digits.data() + digits.size() ||
      value < min || value > max)
    return std::nullopt;
  return value;
}

// "WxH" with each in 1..65536.
inline std::optional<ImageSize> parseWxH(std::string_view text) {
  const auto x = text.find_first_of("xX");
  if (x == std::string_view::npos) return std::nullopt;
  const auto w = parseInteger(text.substr(0, x), 1, 65536), h = parseInteger(text.substr(x + 1), 1, 65536);
  if (!w || !h) return std::nullopt;
  return ImageSize{*w, *h};
}

inline ImageSize parseSize(const std::string& text) {
  if (text.empty()) return {};
  if (const auto s = parseWxH(text)) return *s;
  throw scene::InputError(fmt::format("--size: expected WxH with each in 1..65536 (got \"{}\")", text));
}

// `--cull` and `--two-sided` / `--one-sided`: the visibility contract (scene/visibility.hpp) for
// every object, over the scene file's.
struct VisibilityOverride {
  std::string cull;
  std::optional<bool> twoSided;

  void addTo(CLI::App* sub) {
    sub->add_option("--cull", cull, "back | front | none: the faces every object culls (overrides the scene)")
        ->check(CLI::IsMember(scene::allNames(scene::kCullModeNames)));
    sub->add_flag_function(
        "--two-sided,!--one-sided", [this](std::int64_t n) { twoSided = n > 0; },
        "Light visible back faces with the normal flipped (--one-sided: as it is); overrides the scene");
  }
  void apply(scene::Scene& s) const {
    scene::overrideVisibility(s, cull.empty() ? std::nullopt : scene::valueOf(scene::kCullModeNames, cull), twoSided);
  }
};

// A user's GLSL lighting function (`--shader-lighting`, suite key "shader_lighting"), read whole;
// the gl and vulkan backends run it.
inline void readShaderLighting(const std::filesystem::path& file, const std::string& backend, const std::string& what,
                               realtime::RasterOptions& options) {
  if (!runsGlsl(backend))
    throw scene::InputError(fmt::format("{} {}: only the gl and vulkan backends run GLSL (the backend is {})", what,
                                        file.string(), backend));
  std::ifstream in(file, std::ios::binary);
  if (!in || std::filesystem::is_directory(file))
    throw scene::InputError(fmt::format("{} {}: cannot read the file", what, file.string()));
  options.shaderLighting.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (options.shaderLighting.find_first_not_of(" \t\r\n") == std::string::npos)
    throw scene::InputError(
        fmt::format("{} {}: is empty (it must define Terms shade(vec3 P, vec3 N, vec3 V))", what, file.string()));
  options.shaderLightingName = file.filename().string();
}

// The frame's size (`size`, or the scene camera's) against --max-pixels, before anything is allocated.
inline void checkPixels(const ImageSize& size, int cameraWidth, int cameraHeight, std::size_t maxPixels,
                        const std::string& what) {
  const std::size_t w = std::size_t(size.width ? size.width : cameraWidth);
  const std::size_t h = std::size_t(size.height ? size.height : cameraHeight);
  if (w * h > maxPixels)
    throw scene::InputError(
        fmt::format("{}: {}x{} is {} pixels, more than --max-pixels {}", what, w, h, w * h, maxPixels));
}

// The triangles the frame draws (every object at `segments`, or its own tessellation; analytic
// shapes only when they are tessellated, not for the exact reference) against --max-triangles,
// before any is made: a typo in a tessellation would otherwise exhaust memory.
inline void checkTriangles(const scene::Scene& s, int segments, bool tessellated, std::size_t maxTriangles,
                           const std::string& what) {
  long long total = 0, largest = 0;
  const scene::Object* biggest = nullptr;
  for (const scene::Object& object : s.objects) {
    if (!tessellated && !std::holds_alternative<scene::MeshShape>(object.shape)) continue;
    const long long n = scene::objectTriangles(object, segments);
    total += n;
    if (n > largest) largest = n, biggest = &object;
  }
  if (total > 0 && static_cast<unsigned long long>(total) > maxTriangles)
    throw scene::InputError(
        fmt::format("{}: would draw {} triangles ({} of them object \"{}\"), more than --max-triangles {}", what, total,
                    largest, biggest->name, maxTriangles));
}

// The median of each stage over repeated frames.
class StageTimes {
 public:
  void add(const std::map<std::string, double>& frame) {
    for (const auto& [stage, ms] : frame) samples_[stage].push_back(ms);
  }
  // A realtime frame's stages (either backend).
  void add(const realtime::RasterStats& st) {
    add({{"vertex", st.vertexMs},
         {"setup", st.setupMs},
         {"raster", st.rasterMs},
         {"shade", st.shadeMs},
         {"frame", st.frameMs},
         {"gpu", st.gpuMs}});
  }
  double median(const std::string& stage) const {
    std::vector<double> v = samples_.at(stage);
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  nlohmann::json medians() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [stage, v] : samples_) j[stage] = median(stage);
    return j;
  }

 private:
  std::map<std::string, std::vector<double>> samples_;
};

}  // namespace valo::app
