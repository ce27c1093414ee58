#pragma once
// Suite files (docs/suite.md): the scenes to run and, per scene, the matrix of techniques,
// lighting models, backends, interpolations, tessellations, sizes and references to judge
// against, with gate expressions per suite and per scene. Loading validates everything (every
// scene file is read and every gate parsed) before anything is rendered, and expands the matrix
// into cases in a fixed order, so that shards and merges agree on it.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/suite/expectation.hpp"
#include "app/suite/ignore_region.hpp"
#include "app/suite/mismatch.hpp"
#include "realtime/raster_options.hpp"
#include "reference/reference.hpp"
#include "scene/data_path.hpp"
#include "scene/scene.hpp"

namespace valo::suite {

// One scene of the suite, loaded once and shared by its cases.
struct SuiteScene {
  std::string name;            // the entry's "name", or the scene file's stem
  std::filesystem::path file;  // resolved
  scene::Scene scene;
  std::string contentHash;           // the scene file and every mesh it names (content_hash.hpp)
  int line = 0;                      // where its entry starts in the suite file (for CI annotations)
  std::vector<IgnoreRegion> ignore;  // the entry's "ignore": left out of every metric
};

// A renderer valo did not write, declared under the suite's "renderers" and used as a backend
// (docs/external-renderers.md): valo exports each case's scene, runs `command` with its
// placeholders filled in, and judges the image it writes.
struct ExternalRenderer {
  std::string name;
  std::vector<std::string> command;  // argv; command[0] with a '/' is resolved against the suite's folder
  double timeoutSeconds = 300;
  std::vector<realtime::Shading> techniques;  // those it implements (every case of another is not made)
  std::map<std::string, std::string> env;     // over valo's environment
  std::string output = "exr";                 // what {output} names: exr or png
  // Frames drawn per case, each by its own run told {sample} = 0 .. samples - 1: a stochastic
  // renderer's independent frames, for the bias(α) gate terms. The first is the case's frame.
  int samples = 1;
};

// A user's GLSL lighting function for the gl and vulkan backends' cases (suite key "shader_lighting").
struct ShaderFile {
  std::filesystem::path file;  // resolved
  std::string text, contentHash;
};

// Each "{...}" of a command argument, in order: where its '{' and '}' are, and the name between.
struct Braced {
  std::size_t open = 0, close = 0;
  std::string name;
};
std::vector<Braced> bracedIn(const std::string& arg);

// The placeholders a renderer's command may hold.
inline const std::vector<std::string> kPlaceholders = {"scene",        "gltf",      "camera",   "width",
                                                       "height",       "technique", "lighting", "interpolation",
                                                       "tessellation", "output",    "case",     "sample"};

// What a case renders on the realtime side. Cases that differ only in what they are judged
// against share one realtime frame.
struct RealtimeConfig {
  realtime::Shading technique = realtime::Shading::Phong;
  scene::LightingModel lighting = scene::LightingModel::Phong;
  std::string backend = "soft";                      // soft | gl | vulkan | a renderer of the suite
  std::shared_ptr<const ExternalRenderer> external;  // set when `backend` is a suite renderer
  std::shared_ptr<const ShaderFile> shaderLighting;  // gl and vulkan cases of a scene with "shader_lighting"
  realtime::Interpolation interpolation = realtime::Interpolation::Perspective;
  int tessellation = 0;       // segments; 0: each object's own
  int width = 0, height = 0;  // resolved: never 0
};

struct SuiteCase {
  std::size_t index = 0;   // position in the expanded matrix
  std::string id;          // unique, also the stem of the case's files
  std::string realtimeId;  // shared by the cases of one realtime frame
  std::shared_ptr<const SuiteScene> scene;
  RealtimeConfig realtime;
  bool againstSame = false;  // judged against the ray-cast of its own technique, else exact
  reference::Surface against = reference::Surface::Exact;
  std::string gate;  // "" when no gate applies
  // > 0: the silhouette pixels within 2^-subpixelBits px of the reference's coverage edge are
  // left out, as a rasterizer of that sub-pixel precision may cover them or not ("subpixel_bits").
  int subpixelBits = 0;
};

struct Suite {
  std::string name;
  std::filesystem::path file;
  std::string contentHash;  // the suite file's text
  int frames = 3;           // realtime frames timed per case (the median is reported)
  std::vector<std::shared_ptr<const SuiteScene>> scenes;
  std::map<std::string, std::shared_ptr<const ExternalRenderer>> renderers;
  std::vector<SuiteCase> cases;
  std::vector<MismatchCheck> mismatches;  // the scene entries' "must_differ", expanded
  std::vector<Expectation> expectations;  // "expectations": cases known to fail, and where
};

// Throws scene::InputError naming the suite file, line and key (or the scene file and its
// problem) for anything wrong, including a scene file that does not exist.
Suite loadSuite(const std::filesystem::path& file, const scene::DataPath& dataPath);

}  // namespace valo::suite
