#pragma once
// The reference: one ray per pixel centre, the hit decided by Embree and recomputed in double
// from the double-precision ray, the lighting equation evaluated in double (docs/design.md, "What the
// reference evaluates").

#include <memory>
#include <string>
#include <vector>

#include <optional>

#include "scene/enum_names.hpp"
#include "scene/image.hpp"
#include "scene/lighting.hpp"
#include "scene/scene.hpp"

namespace valo::reference {

enum class Surface {
  Exact,    // analytic shapes as their true shape and normal; meshes with interpolated normals
  Flat,     // the tessellated mesh, lit once per triangle at its centroid with the face normal
  Gouraud,  // the tessellated mesh, lit at its vertices, colours interpolated (perspective-correct)
  Phong,    // the tessellated mesh, lit per pixel with the interpolated, renormalized normal
  Scene,    // each object as flat, gouraud or phong by its own `"shading"` (scene/technique.hpp)
};

inline constexpr scene::EnumNames<Surface, 5> kSurfaceNames{{{Surface::Exact, "exact"},
                                                             {Surface::Flat, "flat"},
                                                             {Surface::Gouraud, "gouraud"},
                                                             {Surface::Phong, "phong"},
                                                             {Surface::Scene, "scene"}}};
inline const char* surfaceName(Surface s) { return scene::nameOf(kSurfaceNames, s); }
// The surface an object's own technique is ray-cast as under Surface::Scene.
constexpr Surface objectSurface(scene::Technique t) {
  return t == scene::Technique::Flat      ? Surface::Flat
         : t == scene::Technique::Gouraud ? Surface::Gouraud
                                          : Surface::Phong;
}

struct ReferenceOptions {
  Surface surface = Surface::Exact;
  int width = 0, height = 0;  // 0: the camera's size (the field of view is kept)
  bool aov = false;           // add Z, N.X N.Y N.Z, id and the ambient/diffuse/specular channels
  int segments = 0;           // > 0: --tessellation override for flat/gouraud/phong
  int threads = 0;            // 0: every core
  // Re-intersect each mesh hit in double and, where the double hit falls outside Embree's
  // triangle, take the neighbour that contains it. Off only to show what it fixes.
  bool refine = true;
  bool specialize = true;  // compile-time kernels for the scene's features; off: the general one
  bool packets = true;     // 16-wide coherent packets; off: one rtcIntersect1 per ray (the naive baseline)
};

// Times in milliseconds and counts of one frame.
struct ReferenceStats {
  double buildMs = 0;  // Embree scene and BVH (once per Reference, not per frame)
  double setupMs = 0;  // per-vertex and per-face lighting for gouraud/flat (once per Reference)
  // The stages of a frame run interleaved tile by tile: these are the workers' time in each
  // stage, summed and divided by the number of workers.
  double hitMs = 0;      // ray generation and traversal
  double shadeMs = 0;    // double-precision refinement, lighting and the image writes
  double frameMs = 0;    // hit + shade + image assembly
  std::size_t rays = 0;  // rays cast (pixels inside the geometry's screen bounds)
  std::size_t hits = 0;
  std::size_t leaks = 0;             // primary hits on a back face of a closed mesh
  std::size_t refinedHits = 0;       // hits moved to a neighbouring triangle by refinement
  std::size_t unresolvedHits = 0;    // double hit inside no candidate triangle (kept, clamped)
  std::size_t outsideHits = 0;       // hits shaded with barycentrics outside their triangle (0 when refined)
  std::vector<std::string> explain;  // which specializations and culling applied
};

struct ReferenceResult {
  scene::Image image;
  ReferenceStats stats;
};

// What the reference computes at one pixel, in double.
struct Sample {
  std::uint32_t object = 0;            // index into scene.objects
  double t = 0;                        // the ray parameter: the view depth of the hit
  glm::dvec3 position{0}, normal{0};   // world space
  scene::LightingTerms<double> terms;  // colour = terms.total()
  std::uint32_t triangle = 0;          // meshes: the hit triangle and its barycentrics
  glm::dvec3 barycentric{0};
  bool moved = false, unresolved = false, outside = false, leak = false;  // see ReferenceStats
};

// A scene prepared for ray casting: the Embree scene and BVH are built once; render() may be
// called many times (timing, or several sizes).
class Reference {
 public:
  Reference(const scene::Scene& scene, const ReferenceOptions& options);
  ~Reference();
  Reference(const Reference&) = delete;
  Reference& operator=(const Reference&) = delete;

  // One frame. Passing the previous frame's image reuses its memory when the size matches.
  ReferenceResult render(scene::Image reuse = {}) const;

  // The hit stage alone (rays generated and traced, nothing shaded): the number of rays that hit.
  // For measuring traversal throughput.
  std::size_t trace() const;
  std::size_t rayCount() const;

  // The ray through image point (x, y) (a pixel centre is (i + 0.5, j + 0.5)), evaluated exactly
  // as render() does, with every quantity in double; nullopt for background.
  std::optional<Sample> probe(double x,
                              double y) const;  // rays a frame casts (pixels inside the geometry's screen bounds)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One frame: Reference(scene, options).render().
ReferenceResult renderReference(const scene::Scene& scene, const ReferenceOptions& options);

}  // namespace valo::reference
