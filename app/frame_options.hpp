#pragma once
// Options shared by the subcommands that render frames (reference, raster): the image size, the
// repeat count and the stage-time statistics.

#include <algorithm>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"
#include "scene/scene.hpp"

namespace valo::app {

struct ImageSize {
  int width = 0, height = 0;  // 0: the scene camera's
};

// "WxH" with each in 1..65536.
inline ImageSize parseSize(const std::string& text) {
  ImageSize s;
  char x = 0, extra = 0;
  if (text.empty()) return s;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &s.width, &x, &s.height, &extra) != 3 || (x != 'x' && x != 'X') ||
      s.width < 1 || s.height < 1 || s.width > 65536 || s.height > 65536)
    throw scene::InputError(fmt::format("--size: expected WxH with each in 1..65536 (got \"{}\")", text));
  return s;
}

// `--cull` and `--two-sided` / `--one-sided`: the visibility contract (scene/visibility.hpp) for
// every object, over the scene file's.
struct VisibilityOverride {
  std::string cull;
  std::optional<bool> twoSided;

  void addTo(CLI::App* sub) {
    sub->add_option("--cull", cull, "back | front | none: the faces every object culls (overrides the scene)")
        ->check(CLI::IsMember({"back", "front", "none"}));
    sub->add_flag_function(
        "--two-sided,!--one-sided", [this](std::int64_t n) { twoSided = n > 0; },
        "Light visible back faces with the normal flipped (--one-sided: as it is); overrides the scene");
  }
  void apply(scene::Scene& s) const {
    std::optional<scene::CullMode> mode;
    if (!cull.empty())
      mode = cull == "back" ? scene::CullMode::Back : cull == "front" ? scene::CullMode::Front : scene::CullMode::None;
    scene::overrideVisibility(s, mode, twoSided);
  }
};

// The frame's size (`size`, or the scene camera's) against --max-pixels, before anything is allocated.
inline void checkPixels(const ImageSize& size, int cameraWidth, int cameraHeight, std::size_t maxPixels,
                        const std::string& what) {
  const std::size_t w = std::size_t(size.width ? size.width : cameraWidth);
  const std::size_t h = std::size_t(size.height ? size.height : cameraHeight);
  if (w * h > maxPixels)
    throw scene::InputError(
        fmt::format("{}: {}x{} is {} pixels, more than --max-pixels {}", what, w, h, w * h, maxPixels));
}

// The median of each stage over repeated frames.
class StageTimes {
 public:
  void add(const std::map<std::string, double>& frame) {
    for (const auto& [stage, ms] : frame) samples_[stage].push_back(ms);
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
