#pragma once
// What the GL and Vulkan backends share, free of either API: the GLSL program assembled for a
// scene's features (realtime/shaders/, the same sources for both), the vertex streams the
// shaders read, and where each colour target's values go among the image channels.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "realtime/raster_options.hpp"
#include "scene/lighting_kernel.hpp"
#include "scene/mesh.hpp"
#include "scene/scene.hpp"

namespace valo::realtime {

// The two stages' sources: a header of defines (the GLSL counterpart of the C++ kernel
// instantiation), lighting_interface.glsl, the lighting function (valo's lighting.glsl or the
// user's --shader-lighting, placed with #line as realtime/shader_log.hpp expects) and the stage.
// `shading`: the technique drawn (an object's, never Scene); `version`: the GLSL version, 330 or 450.
struct ShaderSources {
  std::string vertex, fragment;
  bool user = false;  // the lighting function is the user's
};
ShaderSources shaderSources(const scene::Scene& frameScene, const RasterOptions& options, Shading shading,
                            const scene::LightingFeatures& features, int version);

// One object's vertices as raster.vert reads them. Indexed (Gouraud, Phong, unlit): position and
// normal per vertex. Flat and wireframe: three vertices per triangle, each with its position, the
// face normal (flat) or vertex normal (wireframe), the triangle's centroid (computed in float, as
// the software rasterizer does) and its barycentric corner; flat's provoking-vertex variant puts
// the first vertex's normal and position where the face normal and centroid are.
struct VertexStream {
  std::vector<float> vertices;
  std::vector<std::uint32_t> indices;  // empty: unindexed
  int attributes = 2;                  // vec3 attributes per vertex: 2 or 4
  std::size_t vertexCount() const { return vertices.size() / std::size_t(attributes * 3); }
  std::size_t drawCount() const { return indices.empty() ? vertexCount() : indices.size(); }
};
VertexStream vertexStream(const scene::Mesh& mesh, Shading shading, scene::FlatNormal flatNormal);

// The fragment shader's colour targets (shaders/raster.frag): location 0, and with AOV 1 to 4.
inline constexpr int kAovTargets = 4;
inline int colourTargets(bool aov) { return aov ? 1 + kAovTargets : 1; }
// The image channel each target's four values go to (-1: dropped).
std::array<std::array<int, 4>, 1 + kAovTargets> targetChannels();
// The value each target is cleared to: the background (alpha 0, no coverage) in location 0, no
// object (id -1) in the id target, zero elsewhere.
std::array<float, 4> targetClear(const scene::Scene& frameScene, int target);

}  // namespace valo::realtime
