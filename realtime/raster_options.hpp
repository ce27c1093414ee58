#pragma once
// What `valo raster` renders and how: the shading technique (docs/design.md, "Shading techniques"),
// the interpolation, the size, and the statistics of a frame.

#include <optional>
#include <string>
#include <vector>

#include "scene/enum_names.hpp"
#include "scene/lighting.hpp"
#include "scene/technique.hpp"

namespace valo::realtime {

// Scene: each object with its own `"shading"` (scene/technique.hpp), the thesis' hybrid.
enum class Shading { Flat, Gouraud, Phong, Unlit, Wireframe, Scene };
enum class Interpolation {
  Perspective,  // GL's `smooth` (GL 4.6 eq. 14.9)
  Screen,       // GL's `noperspective`: the thesis' scanline interpolation, linear in the image
};

inline constexpr scene::EnumNames<Shading, 6> kShadingNames{{{Shading::Flat, "flat"},
                                                             {Shading::Gouraud, "gouraud"},
                                                             {Shading::Phong, "phong"},
                                                             {Shading::Unlit, "unlit"},
                                                             {Shading::Wireframe, "wireframe"},
                                                             {Shading::Scene, "scene"}}};
// The lit techniques the thesis compares, which suites and studies sweep: the three, and each
// object with its own.
inline constexpr scene::EnumNames<Shading, 4> kTechniqueNames{
    {{Shading::Flat, "flat"}, {Shading::Gouraud, "gouraud"}, {Shading::Phong, "phong"}, {Shading::Scene, "scene"}}};
inline constexpr scene::EnumNames<Interpolation, 2> kInterpolationNames{
    {{Interpolation::Perspective, "perspective"}, {Interpolation::Screen, "screen"}}};
inline const char* shadingName(Shading s) { return scene::nameOf(kShadingNames, s); }
inline const char* interpolationName(Interpolation i) { return scene::nameOf(kInterpolationNames, i); }

// The technique an object is drawn with: its own under Shading::Scene, the frame's otherwise.
constexpr Shading objectShading(Shading frame, scene::Technique own) {
  if (frame != Shading::Scene) return frame;
  return own == scene::Technique::Flat      ? Shading::Flat
         : own == scene::Technique::Gouraud ? Shading::Gouraud
                                            : Shading::Phong;
}

struct RasterOptions {
  Shading shading = Shading::Phong;
  std::optional<scene::LightingModel> lighting;  // overrides the scene's lighting_model
  Interpolation interpolation = Interpolation::Perspective;
  int segments = 0;           // > 0: --tessellation override
  int width = 0, height = 0;  // 0: the camera's
  bool aov = false;           // add Z, N.X N.Y N.Z, id and the ambient/diffuse/specular channels
  int threads = 0;            // 0: every core
  bool specialize = true;     // compile-time lighting kernels for the scene's features
  bool countWrites = false;   // count, per pixel, the triangles that cover its centre (crack tests)
  // GL backend: GLSL that replaces valo's lighting function (`--shader-lighting`; what it must
  // define: realtime/shaders/lighting_interface.glsl), and the file name its compile errors
  // are reported against. Empty: valo's own lighting.glsl.
  std::string shaderLighting, shaderLightingName;
};

struct RasterStats {
  double vertexMs = 0;  // transform, per-vertex lighting
  double setupMs = 0;   // clipping, culling, snapping, binning
  double rasterMs = 0;  // coverage and depth (workers' time / workers)
  double shadeMs = 0;   // per-pixel interpolation and lighting (workers' time / workers)
  double frameMs = 0;
  double gpuMs = 0;               // GL backend: GL_TIME_ELAPSED of the draws
  std::size_t triangles = 0;      // submitted
  std::size_t backCulled = 0;     // faces on the side the object culls (scene/visibility.hpp)
  std::size_t frustumCulled = 0;  // entirely outside the view volume, or covering no pixel centre
  std::size_t clipped = 0;        // crossing the near plane or the guard band
  std::size_t drawn = 0;          // set up and binned
  std::size_t tilesTouched = 0, tiles = 0;
  // What drew it: "valo soft (x86-64-v4)", or GL's version and renderer strings
  // ("4.5 (Core Profile) Mesa 22.3.6 / llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string device;
  std::vector<std::string> explain;
};

}  // namespace valo::realtime
