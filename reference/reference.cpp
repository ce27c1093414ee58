#include "reference/reference.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <glm/gtc/matrix_transform.hpp>

#include "reference/embree_scene.hpp"
#include "reference/triangle_intersect.hpp"
#include "scene/frame_channels.hpp"
#include "scene/isa.hpp"
#include "scene/lighting_lanes.hpp"
#include "scene/weld.hpp"

namespace valo::reference {
namespace {

using scene::LightingTerms;
using Channel = scene::FrameChannel;
using Clock = std::chrono::steady_clock;
using DLanes = scene::Lanes<double>;
using DVec3L = scene::Vec3L<double>;
constexpr int kLanes = scene::kLanes;
// A packet's rays are a 4x4 block of pixels, which trace faster than 8x2 blocks
// (docs/performance.md, "reference/").
constexpr int kPacketWidth = 4, kPacketHeight = RayPacket::kSize / kPacketWidth;
// 32x32-pixel tiles at multiples of 32, so a row's groups of kLanes pixels start 32-byte aligned
// in an RGBA image (scene::streamPixels).
constexpr int kTile = 32;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  std::size_t area() const { return x1 > x0 && y1 > y0 ? std::size_t(x1 - x0) * std::size_t(y1 - y0) : 0; }
};

// One object as the reference sees it.
struct ObjectData {
  const scene::Object* object = nullptr;
  Surface surface = Surface::Exact;  // the options', or under Surface::Scene the object's own
  bool analytic = false;             // exact surface of a sphere, plane or torus
  // Analytic: the world <-> object transforms (the ray is intersected in object space).
  glm::dmat4 objectFromWorld{1};
  glm::dmat3 normalWorldFromObject{1};
  // Triangles: the world-space mesh the rasterizer draws, and for refinement the triangles around
  // each welded position (CSR: around[aroundStart[p] .. aroundStart[p + 1]]).
  scene::Mesh mesh;
  std::vector<std::uint32_t> positionOf;
  std::vector<std::uint32_t> aroundStart, around;
  // Flat: terms per triangle (at the centroid, with the normal facing the eye where two-sided
  // lighting flips it); gouraud: terms per vertex, and with two-sided lighting also with the
  // normal flipped, for the back faces.
  std::vector<LightingTerms<double>> faceTerms, vertexTerms, vertexBackTerms;
  scene::Bounds bounds;
  // A closed mesh wholly beyond the near plane with the eye outside it: its nearest surface
  // along any ray is a front face, so back-face culling needs no filter, and a visible back face
  // is a ray that slipped through the surface (a leak).
  bool seenFromOutside = false;
  bool cullFilter = false;  // its culled side is rejected by Embree's filter (embree_scene.cpp)
};

void buildAdjacency(ObjectData& o) {
  const scene::Welding w = scene::weldPositions(o.mesh.positions);
  o.positionOf = w.idOf;
  o.aroundStart.assign(w.count + 1, 0);
  for (const glm::uvec3& t : o.mesh.triangles)
    for (int k = 0; k < 3; ++k) ++o.aroundStart[o.positionOf[t[k]] + 1];
  for (std::size_t p = 0; p < w.count; ++p) o.aroundStart[p + 1] += o.aroundStart[p];
  o.around.resize(o.aroundStart.back());
  std::vector<std::uint32_t> fill(o.aroundStart.begin(), o.aroundStart.end() - 1);
  for (std::uint32_t t = 0; t < o.mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) o.around[fill[o.positionOf[o.mesh.triangles[t][k]]]++] = t;
}

glm::dvec3 corner(const scene::Mesh& m, std::uint32_t t, int k) { return glm::dvec3(m.positions[m.triangles[t][k]]); }

// A mesh hit recomputed in double.
struct MeshHit {
  std::uint32_t triangle;
  TriangleHit hit;
  bool moved = false;       // refinement took a neighbour of Embree's triangle
  bool unresolved = false;  // no candidate contains the double hit
};

// PrimaryRays::throughPixel for W image points, operation for operation: the hit stage traces
// these rays and the shade stage recomputes them, so both must be the same to the last bit. A
// half at a time where a vector of W doubles is split (scene::kSplitLanes): the camera's vectors
// are then broadcast to a register each, not joined into split vectors.
template <int W = kLanes>
[[gnu::always_inline]] inline scene::Vec3L<double, W> throughPixels(const scene::Camera::PrimaryRays& rays,
                                                                    scene::Lanes<double, W> x,
                                                                    scene::Lanes<double, W> y) {
  if constexpr (scene::kSplitLanes<scene::Lanes<double, W>>) {
    return scene::byHalves([&](auto xHalf, auto yHalf) { return throughPixels<W / 2>(rays, xHalf, yHalf); }, x, y);
  } else {
    const scene::Lanes<double, W> sx = (x - rays.halfWidth) * rays.scaleX, sy = (rays.halfHeight - y) * rays.scaleY;
    return (scene::splat<double, W>(rays.right) * sx + scene::splat<double, W>(rays.up) * sy) -
           scene::splat<double, W>(rays.back);
  }
}

glm::dvec3 lane(const DVec3L& v, int k) { return {v.x[k], v.y[k], v.z[k]}; }
void setLane(DVec3L& v, int k, const glm::dvec3& value) { v.x[k] = value.x, v.y[k] = value.y, v.z[k] = value.z; }

// kLanes pixels of a row in the shade stage, one per lane: what Sample (reference.hpp) holds for
// one pixel, lane by lane, so that the surfaces and the lighting are computed kLanes at a time.
struct SampleLanes {
  std::uint32_t hit = 0, analytic = 0;  // bit k: lane k hit something; of those, an analytic shape
  std::uint32_t moved = 0, unresolved = 0, outside = 0, leak = 0;  // bit k: see ReferenceStats
  std::uint32_t object[kLanes], triangle[kLanes];
  DLanes t{};
  DVec3L D, P{}, N{}, barycentric{};  // D: the rays (PrimaryRays::throughPixel)
  scene::TermsL<double> terms;

  // For the next pixels: no lane hit anything yet. The lanes keep the last pixels' values, which
  // only a lane the new masks leave out still holds, and no such lane is read into a result, so
  // one SampleLanes serves a whole tile (value-initializing its 1.2 KB for every eight pixels was
  // 5 % of the exact sphere's frame).
  void clearMasks() { hit = analytic = moved = unresolved = outside = leak = 0; }
};

// A tile's hits, one array per worker: traceTile writes each before it is read, so an array per
// task (TBB's tasks are a tile or a few) would only be constructed again, 24 KB each time.
using TileHits = tbb::enumerable_thread_specific<std::vector<PrimaryHit>>;

// The lanes of `among` (bits) whose object is the lowest one's: one pass of a per-object loop.
std::uint32_t lanesOfObject(const std::uint32_t* object, std::uint32_t among) {
  const std::uint32_t id = object[std::countr_zero(among)];
  std::uint32_t lanes = 0;
  for (std::uint32_t rest = among; rest != 0; rest &= rest - 1)
    if (object[std::countr_zero(rest)] == id) lanes |= rest & -rest;
  return lanes;
}

// `hit`: the double ray's hit on Embree's triangle, which is not strictly inside it.
MeshHit refineHit(const ObjectData& o, std::uint32_t triangle, const TriangleHit& hit, const Ray& ray, double tMin) {
  const auto at = [&](std::uint32_t t) {
    return intersectTriangle(ray, corner(o.mesh, t, 0), corner(o.mesh, t, 1), corner(o.mesh, t, 2));
  };
  // Only a visible side may take the hit (the culling contract, as Embree's filter applies it).
  const auto visible = [&](std::uint32_t t) {
    const glm::dvec3 a = corner(o.mesh, t, 0);
    return scene::visibleSide(o.object->visibility.cull,
                              glm::dot(ray.direction, glm::cross(corner(o.mesh, t, 1) - a, corner(o.mesh, t, 2) - a)));
  };
  MeshHit result{triangle, hit};
  // Embree's float hit lies on or across an edge of its triangle: the double hit belongs to the
  // nearest triangle around its corners that contains it (the smallest index on an exact tie, so
  // the choice does not depend on Embree's traversal order).
  bool found = false;
  MeshHit best = result;
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t p = o.positionOf[o.mesh.triangles[triangle][k]];
    for (std::uint32_t i = o.aroundStart[p]; i < o.aroundStart[p + 1]; ++i) {
      const std::uint32_t t = o.around[i];
      const TriangleHit h = at(t);
      if (!h.inside() || !(h.t > tMin) || !visible(t)) continue;
      if (!found || h.t < best.hit.t || (h.t == best.hit.t && t < best.triangle)) best = {t, h}, found = true;
    }
  }
  if (!found) {
    // Between triangles (a crack in an open mesh, or the ray grazes the silhouette): keep Embree's
    // triangle, with the barycentrics clamped onto it.
    result.unresolved = true;
    glm::dvec3& b = result.hit.barycentric;
    b = glm::max(b, glm::dvec3(0));
    b /= b.x + b.y + b.z;
    return result;
  }
  best.moved = best.triangle != triangle;
  return best;
}

}  // namespace

struct Reference::Impl {
  scene::Scene scene;   // in render space (scene::eyeCentered)
  glm::dvec3 worldEye;  // the camera's world position: render space + worldEye = world space
  ReferenceOptions options;
  int width, height;
  std::vector<ObjectData> objects;
  scene::LightingFeatures features;
  scene::PreparedLights<double> lights;
  std::vector<scene::LaneMaterial<double>> laneMaterials;  // per object
  std::unique_ptr<EmbreeScene> embree;
  std::unique_ptr<tbb::task_arena> arena;
  scene::Isa isa = scene::kernelIsa();  // what the tiles run at (scene/isa.hpp)
  double buildMs = 0, setupMs = 0;

  PixelRect rect;  // the pixels cast: screenRect(), once the objects are built
  // Whether every vertex lies beyond the near plane (a mesh's surface is their convex hull's).
  bool beyondNear(const scene::Mesh& mesh) const;
  PixelRect screenRect() const;
  template <typename Kernel>
  void precomputeTerms(Kernel);
  template <typename Kernel>
  ReferenceResult renderWith(Kernel, scene::Image&& reuse) const;
  // What a frame's tiles count, per thread.
  struct TileCounts {
    std::size_t hits = 0, leaks = 0, moved = 0, unresolved = 0, outside = 0;
    double hitMs = 0, shadeMs = 0;  // thread time
  };
  // One tile: its hit stage (traceTile into `hits`), then its shade stage into `image`.
  template <typename Kernel>
  void renderTile(const scene::Camera::PrimaryRays& rays, int tile, PrimaryHit* hits, scene::Image& image,
                  TileCounts& n) const;
  // Lanes 0 .. count - 1 of `s` into a row of pixels from `px` on: colour and coverage, and the AOVs.
  void writeSamples(const SampleLanes& s, int count, float* px, int stride) const;
  // Lanes 0 .. count - 1 of `s`, whose rays are s.D and primary hits hitOf(0 .. count - 1):
  // every hit recomputed in double, then lit in double.
  template <typename Kernel, typename HitOf>
  void shade(const HitOf& hitOf, int count, SampleLanes& s) const;
  // The surfaces of the lanes `mesh` (bits), whose Embree hit is a mesh's: each hit refined in
  // double, its position, normal and, for flat and gouraud, its lighting terms. Returns the
  // lanes it leaves alone because an analytic shape is nearer, whose surfaces
  // analyticSurfaces() computes.
  template <typename HitOf>
  std::uint32_t meshSurfaces(const HitOf& hitOf, std::uint32_t mesh, SampleLanes& s) const;
  void analyticSurfaces(SampleLanes& s) const;
  // The lanes of `s.hit` whose lighting meshSurfaces leaves to light(): exact and phong surfaces
  // are lit per hit.
  std::uint32_t litPerPixel(const SampleLanes& s) const;
  // The lanes of `candidates` (mesh hits) on a phong surface under the thesis' unrenormalized normal.
  std::uint32_t interpolatedLanes(const SampleLanes& s, std::uint32_t candidates) const;
  template <typename Kernel>
  void light(SampleLanes& s, std::uint32_t lanes) const;
  // The frame in kTile x kTile tiles, row by row: tile i's pixels [x0, x1) x [y0, y1).
  int tileCount() const { return (width + kTile - 1) / kTile * ((height + kTile - 1) / kTile); }
  PixelRect tileRect(int tile) const;
  // The hit stage of a tile: its hits in packet order (pixel k of a packet is hit k of its 16,
  // packets row by row). Returns how many it wrote: none where the tile lies outside `rect`.
  int traceTile(const scene::Camera::PrimaryRays& rays, int tile, PrimaryHit* hits) const;
  // Embree's hits of a packet's rays, as options.packets asks: one packet, or one ray at a time.
  void traceFrom(const RayPacket& p, PrimaryHit* hits) const;
  void fillPacket(RayPacket& p, const scene::Camera::PrimaryRays& rays, int bx, int by, int xEnd, int yEnd) const;
};

Reference::Reference(const scene::Scene& s, const ReferenceOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene::sceneForFrame(s, options.width, options.height);
  m.worldEye = s.camera.position;
  m.options = options;
  m.width = m.scene.camera.width;
  m.height = m.scene.camera.height;
  m.arena =
      options.threads > 0 ? std::make_unique<tbb::task_arena>(options.threads) : std::make_unique<tbb::task_arena>();
  m.features = scene::LightingFeatures::select(m.scene, options.specialize);
  m.lights = scene::PreparedLights<double>::of(m.scene);
  for (const scene::Object& obj : m.scene.objects) m.laneMaterials.emplace_back(obj.material);

  const auto buildStart = Clock::now();
  m.objects.resize(s.objects.size());
  std::vector<Geometry> geometries;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const scene::Object& obj = m.scene.objects[i];
    ObjectData& o = m.objects[i];
    o.object = &obj;
    o.surface = options.surface != Surface::Scene ? options.surface : objectSurface(obj.shading);
    o.analytic = o.surface == Surface::Exact && !std::holds_alternative<scene::MeshShape>(obj.shape);
    if (o.analytic) {
      const glm::dmat4 worldFromObject = obj.transform.worldFromObject();
      o.objectFromWorld = glm::inverse(worldFromObject);
      o.normalWorldFromObject = obj.transform.normalWorldFromObject();
      const scene::Bounds local = std::visit(
          [](const auto& shape) -> scene::Bounds {
            if constexpr (requires { boundsOf(shape); })
              return boundsOf(shape);
            else
              return {};
          },
          obj.shape);
      for (int c = 0; c < 8; ++c) {
        const glm::dvec3 p((c & 1) ? local.max.x : local.min.x, (c & 2) ? local.max.y : local.min.y,
                           (c & 4) ? local.max.z : local.min.z);
        o.bounds.extend(glm::dvec3(worldFromObject * glm::dvec4(p, 1.0)));
      }
      // m.scene outlives it
      geometries.push_back(AnalyticGeometry{PlacedShape(obj.shape, o.objectFromWorld, obj.visibility.cull), o.bounds});
    } else {
      o.mesh = scene::objectMesh(obj, o.surface == Surface::Exact ? 0 : options.segments);
      o.bounds = o.mesh.bounds();
      buildAdjacency(o);
      o.seenFromOutside = o.mesh.closed && m.beyondNear(o.mesh) &&
                          !(std::abs(scene::windingNumber(o.mesh, m.scene.camera.position)) > 0.5);
      o.cullFilter = obj.visibility.cull == scene::CullMode::Front ||
                     (obj.visibility.cull == scene::CullMode::Back && !o.seenFromOutside);
      // m.objects is not resized again
      geometries.push_back(TriangleGeometry{&o.mesh, o.cullFilter ? obj.visibility.cull : scene::CullMode::None});
    }
  }
  m.arena->execute([&] { m.embree = std::make_unique<EmbreeScene>(std::move(geometries), m.isa); });
  m.rect = m.screenRect();
  m.buildMs = msSince(buildStart);

  const auto setupStart = Clock::now();
  scene::dispatchLighting(m.features, [&](auto kernel) { m.precomputeTerms(kernel); });
  m.setupMs = msSince(setupStart);
}

Reference::~Reference() = default;

template <typename Kernel>
void Reference::Impl::precomputeTerms(Kernel) {
  const glm::dvec3 eye = scene.camera.position;
  for (ObjectData& o : objects) {
    if (o.surface != Surface::Flat && o.surface != Surface::Gouraud) continue;
    const scene::Material& mat = o.object->material;
    const scene::Mesh& mesh = o.mesh;
    if (o.surface == Surface::Flat) {
      o.faceTerms.resize(mesh.triangleCount());
      arena->execute([&] {
        tbb::parallel_for(std::size_t(0), mesh.triangleCount(), [&](std::size_t t) {
          const auto tri = static_cast<std::uint32_t>(t);
          const glm::dvec3 a = corner(mesh, tri, 0), b = corner(mesh, tri, 1), c = corner(mesh, tri, 2);
          const glm::dvec3 n = glm::cross(b - a, c - a);
          // valo's flat: the face normal at the centroid; the thesis' variant: the first vertex's
          // normal at that vertex (scene/variants.hpp).
          const bool provoking = scene.variants.flatNormal == scene::FlatNormal::Provoking;
          const glm::dvec3 P = provoking ? a : (a + b + c) / 3.0;
          glm::dvec3 N = provoking            ? glm::normalize(glm::dvec3(mesh.normals[mesh.triangles[t].x]))
                         : glm::length(n) > 0 ? glm::normalize(n)
                                              : glm::dvec3(0);
          // A triangle faces the eye from one side only: d . n has one sign over its plane.
          if (o.object->visibility.twoSided && glm::dot(a - eye, n) > 0) N = -N;
          o.faceTerms[t] = Kernel::shade(lights, mat, P, N, glm::normalize(eye - P));
        });
      });
    } else {
      const bool twoSided = o.object->visibility.twoSided;
      o.vertexTerms.resize(mesh.vertexCount());
      o.vertexBackTerms.resize(twoSided ? mesh.vertexCount() : 0);
      arena->execute([&] {
        tbb::parallel_for(std::size_t(0), mesh.vertexCount(), [&](std::size_t v) {
          const glm::dvec3 P(mesh.positions[v]), N = glm::normalize(glm::dvec3(mesh.normals[v]));
          o.vertexTerms[v] = Kernel::shade(lights, mat, P, N, glm::normalize(eye - P));
          if (twoSided) o.vertexBackTerms[v] = Kernel::shade(lights, mat, P, -N, glm::normalize(eye - P));
        });
      });
    }
  }
}

bool Reference::Impl::beyondNear(const scene::Mesh& mesh) const {
  const glm::dvec3 eye = scene.camera.position, forward = -scene.camera.frame().back;
  return std::all_of(mesh.positions.begin(), mesh.positions.end(),
                     [&](const glm::vec3& p) { return glm::dot(glm::dvec3(p) - eye, forward) > scene.camera.near; });
}

namespace {

// The clip-space x (or y, row 1) range, over w, of a sphere under an affine transform (an
// ellipsoid) wholly in front of the eye: where the planes x - u w = 0 touch it. A plane pi touches
// the quadric whose dual is Q* where pi^T Q* pi = 0 (Hartley and Zisserman, "Multiple View
// Geometry", 2nd ed., 8.3); the sphere's dual is T diag(r^2, r^2, r^2, -1) T^T, T its centre's
// translation, carried to clip space as M Q* M^T. The plane x - u w is (1, 0, 0, -u) there:
// C00 - 2 u C03 + u^2 C33 = 0, whose two roots are the range's ends (C33 < 0: the plane w = 0
// misses the sphere).
std::array<double, 2> sphereClipRange(const glm::dmat4& clipFromObject, const scene::Sphere& sphere, int row) {
  const glm::dmat4 centre = glm::translate(glm::dmat4(1), sphere.center);
  const double r2 = sphere.radius * sphere.radius;
  const glm::dmat4 dual =
      centre *
      glm::dmat4(glm::dvec4(r2, 0, 0, 0), glm::dvec4(0, r2, 0, 0), glm::dvec4(0, 0, r2, 0), glm::dvec4(0, 0, 0, -1)) *
      glm::transpose(centre);
  const glm::dmat4 C = clipFromObject * dual * glm::transpose(clipFromObject);
  const double a = C[3][3], b = C[3][row], c = C[row][row];
  const double root = std::sqrt(std::max(0.0, b * b - a * c));
  return {(b + root) / a, (b - root) / a};
}

}  // namespace

PixelRect Reference::Impl::screenRect() const {
  // A mesh's pixels lie within its projected vertices' bounds (each triangle is their convex
  // hull), an analytic shape's within its box's projected corners, as long as every point
  // projected is in front of the camera; otherwise the whole image is cast. A sphere's box is
  // loose (at a distance of four radii its corners reach 29 % past its outline on each side):
  // its outline's own range is taken instead (sphereClipRange).
  const PixelRect full{0, 0, width, height};
  const glm::dmat4 clipFromWorld = scene.camera.clipFromWorld();
  struct Extent {
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    bool behind = false;
    void add(double x, double y) {
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
    void add(const Extent& e) {
      x0 = std::min(x0, e.x0), x1 = std::max(x1, e.x1), y0 = std::min(y0, e.y0), y1 = std::max(y1, e.y1);
      behind = behind || e.behind;
    }
  };
  const auto project = [&](Extent& e, const glm::dvec3& p) {
    const glm::dvec4 clip = clipFromWorld * glm::dvec4(p, 1.0);
    e.behind = e.behind || !(clip.w > 1e-12);
    e.add((clip.x / clip.w + 1) * 0.5 * width, (1 - clip.y / clip.w) * 0.5 * height);
  };
  tbb::combinable<Extent> extents;
  arena->execute([&] {
    for (const ObjectData& o : objects) {
      if (o.bounds.empty()) continue;
      if (!o.analytic) {
        const std::vector<glm::vec3>& positions = o.mesh.positions;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, positions.size(), 16384), [&](const auto& r) {
          Extent& e = extents.local();
          for (std::size_t i = r.begin(); i < r.end(); ++i) project(e, glm::dvec3(positions[i]));
        });
        continue;
      }
      Extent box;
      for (int c = 0; c < 8; ++c)
        project(box, {(c & 1) ? o.bounds.max.x : o.bounds.min.x, (c & 2) ? o.bounds.max.y : o.bounds.min.y,
                      (c & 4) ? o.bounds.max.z : o.bounds.min.z});
      if (const auto* sphere = std::get_if<scene::Sphere>(&o.object->shape); sphere && !box.behind) {
        const glm::dmat4 clipFromObject = clipFromWorld * o.object->transform.worldFromObject();
        const auto [xa, xb] = sphereClipRange(clipFromObject, *sphere, 0);
        const auto [ya, yb] = sphereClipRange(clipFromObject, *sphere, 1);
        box = {};
        box.add((xa + 1) * 0.5 * width, (1 - ya) * 0.5 * height);
        box.add((xb + 1) * 0.5 * width, (1 - yb) * 0.5 * height);
      }
      extents.local().add(box);
    }
  });
  Extent e;
  extents.combine_each([&](const Extent& part) { e.add(part); });
  if (e.behind) return full;
  if (!(e.x0 <= e.x1)) return {};
  // One pixel of margin for rounding; pixel i is cast when its centre may be covered.
  const auto clampTo = [](double v, int hi) { return static_cast<int>(std::clamp(v, 0.0, double(hi))); };
  return {clampTo(std::floor(e.x0) - 1, width), clampTo(std::floor(e.y0) - 1, height),
          clampTo(std::ceil(e.x1) + 1, width), clampTo(std::ceil(e.y1) + 1, height)};
}

template <typename Kernel, typename HitOf>
void Reference::Impl::shade(const HitOf& hitOf, int count, SampleLanes& s) const {
  std::uint32_t mesh = 0;
  for (int k = 0; k < count; ++k) {
    const PrimaryHit& h = hitOf(k);
    s.hit |= unsigned(h.triangleObject != kNoObject || h.analyticObject != kNoObject) << k;
    mesh |= unsigned(h.triangleObject != kNoObject) << k;
  }
  s.analytic = s.hit & ~mesh;
  if (mesh != 0) s.analytic |= meshSurfaces(hitOf, mesh, s);
  for (std::uint32_t rest = s.analytic; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    s.object[k] = hitOf(k).analyticObject;
    s.t[k] = hitOf(k).analyticT;
    s.triangle[k] = 0;
  }
  if (s.analytic != 0) analyticSurfaces(s);
  if (const std::uint32_t lanes = litPerPixel(s); lanes != 0) light<Kernel>(s, lanes);
}

template <typename HitOf>
std::uint32_t Reference::Impl::meshSurfaces(const HitOf& hitOf, std::uint32_t mesh, SampleLanes& s) const {
  // Embree's triangles, intersected in double kLanes at a time; the rare hit on or across an edge
  // of its triangle goes through refineHit's search of the neighbours, one lane at a time.
  const glm::dvec3 eye = scene.camera.position;
  DVec3L A{}, B{}, C{}, NA{}, NB{}, NC{};  // corners and their normals; lanes not in `mesh` stay 0
  std::uint32_t leakable = 0, twoSided = 0, flat = 0, gouraud = 0;  // lanes by property of their object
  const auto gather = [&](int k, const scene::Mesh& m, std::uint32_t triangle) {
    const glm::uvec3 tri = m.triangles[triangle];
    s.triangle[k] = triangle;
    setLane(A, k, m.positions[tri.x]), setLane(B, k, m.positions[tri.y]), setLane(C, k, m.positions[tri.z]);
    setLane(NA, k, m.normals[tri.x]), setLane(NB, k, m.normals[tri.y]), setLane(NC, k, m.normals[tri.z]);
  };
  for (std::uint32_t rest = mesh; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    const PrimaryHit& h = hitOf(k);
    s.object[k] = h.triangleObject;
    leakable |= unsigned(objects[h.triangleObject].seenFromOutside) << k;
    twoSided |= unsigned(objects[h.triangleObject].object->visibility.twoSided) << k;
    flat |= unsigned(objects[h.triangleObject].surface == Surface::Flat) << k;
    gouraud |= unsigned(objects[h.triangleObject].surface == Surface::Gouraud) << k;
    gather(k, objects[h.triangleObject].mesh, h.triangle);
  }
  TriangleHitLanes hit = intersectTriangleLanes(eye, s.D, A, B, C);
  std::uint32_t inside = scene::laneBits(hit.inside());
  if (options.refine)
    for (std::uint32_t rest = mesh & ~scene::laneBits(hit.strictlyInside()); rest != 0; rest &= rest - 1) {
      const int k = std::countr_zero(rest);
      const ObjectData& o = objects[s.object[k]];
      const TriangleHit onEmbrees{hit.t[k], lane(hit.barycentric, k), hit.hit[k] != 0};
      const MeshHit mh = refineHit(o, s.triangle[k], onEmbrees, Ray{eye, lane(s.D, k)}, scene.camera.near);
      hit.t[k] = mh.hit.t;
      setLane(hit.barycentric, k, mh.hit.barycentric);
      inside = (inside & ~(1u << k)) | unsigned(mh.hit.inside()) << k;
      s.moved |= unsigned(mh.moved) << k;
      s.unresolved |= unsigned(mh.unresolved) << k;
      if (mh.moved) gather(k, o.mesh, mh.triangle);
    }
  // Lanes where an analytic shape is nearer are left to analyticSurfaces().
  std::uint32_t nearer = 0;
  for (std::uint32_t rest = mesh; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    const PrimaryHit& h = hitOf(k);
    nearer |= unsigned(h.analyticObject != kNoObject && !(hit.t[k] < h.analyticT)) << k;
  }
  mesh &= ~nearer;
  s.moved &= mesh, s.unresolved &= mesh;  // counted for the hits shaded

  const DVec3L faceNormal = cross(B - A, C - A);
  const DVec3L& b = hit.barycentric;
  s.outside |= mesh & ~inside;
  const std::uint32_t back = mesh & scene::laneBits(scene::greater(dot(faceNormal, s.D), 0.0));
  s.leak |= back & leakable;
  const std::uint32_t flip = back & twoSided;  // lit with the normal flipped
  const scene::LaneMask<double> lanes = scene::maskOfBits<double>(mesh);
  s.t = scene::choose(lanes, hit.t, s.t);
  s.P = select<double>(lanes, scene::splat(eye) + s.D * hit.t, s.P);
  s.barycentric = select<double>(lanes, b, s.barycentric);
  flat &= mesh, gouraud &= mesh;
  // Phong, gouraud, and meshes under exact: the interpolated normal, renormalized (lit by light()
  // but for gouraud, whose normal is only the AOV's), or under the thesis' phong_normal variant
  // the phong surface's as it is.
  if (flat != mesh) {
    const DVec3L interpolated = (NA * b.x + NB * b.y) + NC * b.z;
    s.N = select<double>(lanes, normalize(interpolated), s.N);
    if (const std::uint32_t phong = interpolatedLanes(s, mesh & ~flat & ~gouraud); phong != 0)
      s.N = select<double>(scene::maskOfBits<double>(phong), interpolated, s.N);
  }
  if (flat != 0 && scene.variants.flatNormal == scene::FlatNormal::Provoking) {
    s.N = select<double>(scene::maskOfBits<double>(flat), normalize(NA), s.N);  // the normal it is lit with
  } else if (flat != 0) {
    const DLanes length = scene::sqrtLanes(dot(faceNormal, faceNormal));  // glm::length
    // A degenerate triangle's face normal is 0 (as scene/vertex_normals.cpp takes it).
    s.N = select<double>(scene::maskOfBits<double>(flat),
                         select<double>(scene::greater(length, 0.0), normalize(faceNormal), DVec3L{}), s.N);
  }
  if (flip != 0) s.N = select<double>(scene::maskOfBits<double>(flip), -s.N, s.N);
  for (std::uint32_t rest = flat | gouraud; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    const ObjectData& o = objects[s.object[k]];
    LightingTerms<double> t = o.faceTerms.empty() ? LightingTerms<double>{} : o.faceTerms[s.triangle[k]];
    if (o.surface == Surface::Gouraud) {
      // The barycentrics of a ray hit are perspective-correct by construction.
      const glm::uvec3 tri = o.mesh.triangles[s.triangle[k]];
      const std::vector<LightingTerms<double>>& terms = (flip >> k) & 1u ? o.vertexBackTerms : o.vertexTerms;
      const LightingTerms<double>&t0 = terms[tri.x], &t1 = terms[tri.y], &t2 = terms[tri.z];
      const glm::dvec3 w = lane(b, k);
      t = {w.x * t0.ambient + w.y * t1.ambient + w.z * t2.ambient,
           w.x * t0.diffuse + w.y * t1.diffuse + w.z * t2.diffuse,
           w.x * t0.specular + w.y * t1.specular + w.z * t2.specular};
    }
    setLane(s.terms.ambient, k, t.ambient), setLane(s.terms.diffuse, k, t.diffuse),
        setLane(s.terms.specular, k, t.specular);
  }
  return nearer;
}

void Reference::Impl::analyticSurfaces(SampleLanes& s) const {
  // One pass per object among the lanes; lanes of other objects compute what is not kept.
  const DVec3L P = scene::splat(scene.camera.position) + s.D * s.t;
  for (std::uint32_t pending = s.analytic; pending != 0;) {
    const std::uint32_t lanes = lanesOfObject(s.object, pending);
    pending &= ~lanes;
    const ObjectData& o = objects[s.object[std::countr_zero(lanes)]];
    // The world normals at points p, rays d: W of each, W = kLanes or half of it.
    const auto normals = [&]<int W>(const scene::Vec3L<double, W>& p, const scene::Vec3L<double, W>& d) {
      const scene::Vec3L<double, W> local = scene::transformPoint(o.objectFromWorld, p);
      const scene::Vec3L<double, W> localN = std::visit(
          [&](const auto& shape) -> scene::Vec3L<double, W> {
            if constexpr (requires { normalAt(shape, local); })
              return normalAt(shape, local);
            else
              return scene::splat<double, W>(glm::dvec3(0, 0, 1));
          },
          o.object->shape);
      scene::Vec3L<double, W> N = normalize(o.normalWorldFromObject * localN);
      // Two-sided lighting: where the ray meets the back (the outward normal faces away), flipped.
      if (o.object->visibility.twoSided) N = select<double>(scene::greater(dot(N, d), 0.0), -N, N);
      return N;
    };
    // A half at a time where a vector of kLanes doubles is split (scene::kSplitLanes).
    const DVec3L N = scene::kSplitLanes<DLanes> ? scene::byHalves(normals, P, s.D) : normals(P, s.D);
    const scene::LaneMask<double> mask = scene::maskOfBits<double>(lanes);
    s.P = scene::select<double>(mask, P, s.P);
    s.N = scene::select<double>(mask, N, s.N);
  }
}

std::uint32_t Reference::Impl::interpolatedLanes(const SampleLanes& s, std::uint32_t candidates) const {
  if (scene.variants.phongNormal != scene::PhongNormal::Interpolated) return 0;
  std::uint32_t lanes = 0;
  for (std::uint32_t rest = candidates; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    lanes |= unsigned(objects[s.object[k]].surface == Surface::Phong) << k;
  }
  return lanes;
}

std::uint32_t Reference::Impl::litPerPixel(const SampleLanes& s) const {
  if (options.surface != Surface::Scene)
    return options.surface == Surface::Exact || options.surface == Surface::Phong ? s.hit : 0;
  std::uint32_t lit = 0;
  for (std::uint32_t rest = s.hit; rest != 0; rest &= rest - 1) {
    const int k = std::countr_zero(rest);
    lit |= unsigned(objects[s.object[k]].surface == Surface::Phong) << k;
  }
  return lit;
}

template <typename Kernel>
void Reference::Impl::light(SampleLanes& s, std::uint32_t lit) const {
  // scene/lighting_lanes.hpp, one pass per object among the lanes, its material broadcast. Lanes
  // without a hit are lit with N = 0, which lights nothing, and their result is not kept.
  const DVec3L V = -scene::normalize(s.D);  // towards the eye
  for (std::uint32_t pending = lit; pending != 0;) {
    const std::uint32_t lanes = lanesOfObject(s.object, pending);
    pending &= ~lanes;
    const scene::TermsL<double> t =
        scene::shadeLanes<Kernel>(lights, laneMaterials[s.object[std::countr_zero(lanes)]], s.P, s.N, V);
    s.terms = lanes == s.hit ? t : scene::select<double>(scene::maskOfBits<double>(lanes), t, s.terms);
  }
}

template <typename Kernel>
void Reference::Impl::renderTile(const scene::Camera::PrimaryRays& rays, int tile, PrimaryHit* hits,
                                 scene::Image& image, TileCounts& n) const {
  const PixelRect t = tileRect(tile);
  const int tx0 = t.x0, ty0 = t.y0, tx1 = t.x1, ty1 = t.y1;
  // The tile's hits in packet order, as the hit stage writes them.
  const auto hitIndex = [tilePackets = (tx1 - tx0 + kPacketWidth - 1) / kPacketWidth](int x, int y) {
    return (y / kPacketHeight * tilePackets + x / kPacketWidth) * RayPacket::kSize + y % kPacketHeight * kPacketWidth +
           x % kPacketWidth;
  };
  const auto hitStart = Clock::now();
  const bool cast = traceTile(rays, tile, hits) > 0;
  const auto shadeStart = Clock::now();
  n.hitMs += std::chrono::duration<double, std::milli>(shadeStart - hitStart).count();

  // Shade stage: every hit recomputed in double and lit in double, kLanes pixels of a row at a time.
  constexpr DLanes column = {0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5};
  const int stride = image.channelCount();
  SampleLanes s;
  for (int y = ty0; y < ty1; ++y)
    for (int x0 = tx0; x0 < tx1; x0 += kLanes) {
      const int count = std::min(kLanes, tx1 - x0);
      s.clearMasks();
      if (cast) {
        s.D = throughPixels(rays, double(x0) + column, scene::broadcast(double(y) + 0.5));
        shade<Kernel>([&](int k) -> const PrimaryHit& { return hits[hitIndex(x0 - tx0 + k, y - ty0)]; }, count, s);
      }
      n.hits += std::popcount(s.hit);
      n.moved += std::popcount(s.moved);
      n.unresolved += std::popcount(s.unresolved);
      n.outside += std::popcount(s.outside);
      n.leaks += std::popcount(s.leak);
      writeSamples(s, count, image.row(y) + std::size_t(x0) * stride, stride);
    }
  scene::streamFence();  // the streamed pixels are visible once the tile is done
  n.shadeMs += msSince(shadeStart);
}

void Reference::Impl::writeSamples(const SampleLanes& s, int count, float* px, int stride) const {
  // LightingTerms::total(), then rounded to float as the image stores it.
  const DVec3L colour = s.terms.ambient + s.terms.diffuse + s.terms.specular;
  const glm::vec3 background(scene.background);
  if (!options.aov && count == kLanes) {
    using FLanes = scene::Lanes<float>;
    const scene::LaneMask<float> hit = scene::maskOfBits<float>(s.hit);
    const auto channel = [&](const DLanes& c, float none) {
      return hit ? __builtin_convertvector(c, FLanes) : scene::broadcast(none);
    };
    if (scene::streamPixels(px, channel(colour.x, background.x), channel(colour.y, background.y),
                            channel(colour.z, background.z), hit ? scene::broadcast(1.0f) : FLanes{}))
      return;
  }
  for (int k = 0; k < count; ++k, px += stride) {
    if (!((s.hit >> k) & 1u)) {
      px[offset(Channel::R)] = background.x, px[offset(Channel::G)] = background.y;
      px[offset(Channel::B)] = background.z, px[offset(Channel::A)] = 0;
      if (options.aov) {
        std::fill(px + offset(Channel::Z), px + stride, 0.0f);
        px[offset(Channel::Id)] = -1;  // no object
      }
      continue;
    }
    px[offset(Channel::R)] = float(colour.x[k]), px[offset(Channel::G)] = float(colour.y[k]);
    px[offset(Channel::B)] = float(colour.z[k]), px[offset(Channel::A)] = 1;
    if (!options.aov) continue;
    px[offset(Channel::Z)] = float(s.t[k]);  // the ray parameter is the view depth
    px[offset(Channel::NX)] = float(s.N.x[k]), px[offset(Channel::NY)] = float(s.N.y[k]);
    px[offset(Channel::NZ)] = float(s.N.z[k]);
    px[offset(Channel::Id)] = float(s.object[k]);
    for (int c = 0; c < 3; ++c) {
      px[offset(Channel::AmbientR) + c] = float(component(s.terms.ambient, c)[k]);
      px[offset(Channel::DiffuseR) + c] = float(component(s.terms.diffuse, c)[k]);
      px[offset(Channel::SpecularR) + c] = float(component(s.terms.specular, c)[k]);
    }
  }
}

template <typename Kernel>
ReferenceResult Reference::Impl::renderWith(Kernel, scene::Image&& reuse) const {
  const auto frameStart = Clock::now();
  const scene::Camera& cam = scene.camera;
  const scene::Camera::PrimaryRays rays = cam.primaryRays();

  // Every pixel is written below, so an image of the right shape is reused as it is.
  const std::vector<std::string> channels = scene::frameChannels(options.aov);
  scene::Image image = reuse.width() == width && reuse.height() == height && reuse.channels() == channels
                           ? std::move(reuse)
                           : scene::Image(width, height, channels);
  image.metadata.clear();

  tbb::combinable<TileCounts> counts;
  TileHits tileHits(std::size_t(kTile) * kTile);
  arena->execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, tileCount(), 1), [&](const tbb::blocked_range<int>& tiles) {
      PrimaryHit* hits = tileHits.local().data();
      scene::runAt(isa, [&] {
        for (int tile = tiles.begin(); tile < tiles.end(); ++tile)
          renderTile<Kernel>(rays, tile, hits, image, counts.local());
      });
    });
  });

  ReferenceStats stats;
  const TileCounts total = counts.combine([](TileCounts a, const TileCounts& b) {
    a.hits += b.hits, a.leaks += b.leaks, a.moved += b.moved, a.unresolved += b.unresolved, a.outside += b.outside;
    a.hitMs += b.hitMs, a.shadeMs += b.shadeMs;
    return a;
  });
  const double workers = arena->max_concurrency();
  stats.hitMs = total.hitMs / workers;
  stats.shadeMs = total.shadeMs / workers;
  stats.buildMs = buildMs;
  stats.setupMs = setupMs;
  stats.rays = rect.area();
  stats.hits = total.hits;
  stats.leaks = total.leaks;
  stats.refinedHits = total.moved;
  stats.unresolvedHits = total.unresolved;
  stats.outsideHits = total.outside;
  stats.frameMs = msSince(frameStart);

  stats.explain = features.explain();
  stats.explain.push_back(fmt::format("surface: {}", surfaceName(options.surface)));
  if (options.surface == Surface::Scene)
    for (const ObjectData& o : objects)
      stats.explain.push_back(fmt::format("object '{}': {}", o.object->name, surfaceName(o.surface)));
  stats.explain.push_back("instruction set: " + scene::isaDescription(isa));
  stats.explain.push_back(fmt::format("screen bounds: x {}..{}, y {}..{}: {} of {} pixels cast ({:.1f}%)", rect.x0,
                                      rect.x1, rect.y0, rect.y1, rect.area(), std::size_t(width) * height,
                                      100.0 * double(rect.area()) / (double(width) * height)));
  stats.explain.push_back(!options.packets           ? "rays: one rtcIntersect1 per pixel (naive baseline)"
                          : embree->tracesDirectly() ? "rays: 16-wide packets over 32x32-pixel tiles, each shape "
                                                       "intersected directly (a few spheres and planes: no BVH)"
                                                     : fmt::format("rays: 16-wide coherent packets over 32x32-pixel "
                                                                   "tiles, Embree's native packets {} rays wide",
                                                                   embree->nativePacketWidth()));
  stats.explain.push_back(options.refine
                              ? fmt::format("refinement: on ({} hits moved to a neighbouring triangle, {} unresolved)",
                                            total.moved, total.unresolved)
                              : "refinement: off (Embree's triangle kept as it is)");
  stats.explain.push_back(fmt::format("leaks: {} back-face hits on closed meshes seen from outside", total.leaks));
  std::size_t filtered = 0, twoSided = 0, culling[3] = {};
  for (const ObjectData& o : objects) {
    ++culling[int(o.object->visibility.cull)];
    twoSided += o.object->visibility.twoSided;
    filtered += o.cullFilter;
  }
  stats.explain.push_back(
      fmt::format("visibility: cull back {}, front {}, none {} objects ({} meshes through Embree's "
                  "cull filter); two-sided lighting on {}",
                  culling[0], culling[1], culling[2], filtered, twoSided));

  image.metadata["valo:surface"] = surfaceName(options.surface);
  image.metadata["valo:lighting_model"] = scene::lightingModelName(scene.lightingModel);
  image.metadata["valo:leaks"] = std::to_string(total.leaks);
  image.metadata["valo:unresolved_hits"] = std::to_string(total.unresolved);
  if (!scene.file.empty()) image.metadata["valo:scene"] = scene.file.string();
  return {std::move(image), std::move(stats)};
}

void Reference::Impl::fillPacket(RayPacket& p, const scene::Camera::PrimaryRays& rays, int bx, int by, int xEnd,
                                 int yEnd) const {
  // A kPacketWidth x kPacketHeight block of pixel centres; directions scaled to unit view depth,
  // so the interval between the near and far planes (what the rasterizer's clipping keeps) is
  // [near, far] for every ray.
  p.origin = scene.camera.position;
  p.tMin = scene.camera.near;
  p.tMax = scene.camera.far;
  p.active = 0;
  // The pixels of vector v: lane k is pixel v * kLanes + k of the block, row by row.
  static_assert(kPacketWidth == 4 && kLanes == 8);
  constexpr DLanes column = {0, 1, 2, 3, 0, 1, 2, 3}, row = {0, 0, 0, 0, 1, 1, 1, 1};
  constexpr double rowsPerVector = kLanes / kPacketWidth;
  // A pixel is cast where it is in the tile and inside the geometry's screen bounds.
  const double x0 = std::max(rect.x0, bx), x1 = std::min(rect.x1, xEnd);
  const double y0 = std::max(rect.y0, by), y1 = std::min(rect.y1, yEnd);
  for (int v = 0; v < RayPacket::kVectors; ++v) {
    const DLanes x = double(bx) + column, y = (double(by) + v * rowsPerVector) + row;
    p.direction[v] = throughPixels(rays, x + 0.5, y + 0.5);
    p.active |= scene::laneBits(scene::greaterEqual(x, x0) & scene::less(x, x1) & scene::greaterEqual(y, y0) &
                                scene::less(y, y1))
                << (v * kLanes);
  }
}

PixelRect Reference::Impl::tileRect(int tile) const {
  const int tilesX = (width + kTile - 1) / kTile;
  const int x0 = tile % tilesX * kTile, y0 = tile / tilesX * kTile;
  return {x0, y0, std::min(width, x0 + kTile), std::min(height, y0 + kTile)};
}

int Reference::Impl::traceTile(const scene::Camera::PrimaryRays& rays, int tile, PrimaryHit* hits) const {
  // Embree over 4x4-pixel packets, pixels outside the geometry's screen bounds left inactive (a
  // tile wholly outside casts nothing, and is background).
  const PixelRect t = tileRect(tile);
  if (!(t.x0 < rect.x1 && rect.x0 < t.x1 && t.y0 < rect.y1 && rect.y0 < t.y1)) return 0;
  PrimaryHit* out = hits;
  for (int by = t.y0; by < t.y1; by += kPacketHeight)
    for (int bx = t.x0; bx < t.x1; bx += kPacketWidth, out += RayPacket::kSize) {
      RayPacket p;
      fillPacket(p, rays, bx, by, t.x1, t.y1);
      if (p.active != 0)
        traceFrom(p, out);
      else
        std::fill(out, out + RayPacket::kSize, PrimaryHit{});
    }
  return int(out - hits);
}

void Reference::Impl::traceFrom(const RayPacket& p, PrimaryHit* hits) const {
  if (options.packets) return embree->trace(p, hits);
  for (int k = 0; k < RayPacket::kSize; ++k) {
    hits[k] = PrimaryHit{};
    const DVec3L& d = p.direction[k / kLanes];
    const int l = k % kLanes;
    if ((p.active >> k) & 1u) embree->traceSingle(p.origin, {d.x[l], d.y[l], d.z[l]}, p.tMin, p.tMax, hits[k]);
  }
}

std::optional<Sample> Reference::probe(double x, double y) const {
  const Impl& m = *impl_;
  const scene::Camera& cam = m.scene.camera;
  const glm::dvec3 d = cam.primaryRays().throughPixel(x, y);
  PrimaryHit hit;
  m.embree->traceSingle(cam.position, d, cam.near, cam.far, hit);
  if (hit.triangleObject == kNoObject && hit.analyticObject == kNoObject) return std::nullopt;
  SampleLanes s;
  s.D = scene::splat(d);
  scene::dispatchLighting(
      m.features, [&](auto kernel) { m.shade<decltype(kernel)>([&](int) -> const PrimaryHit& { return hit; }, 1, s); });
  Sample sample;
  sample.object = s.object[0];
  sample.t = s.t[0];
  sample.position = lane(s.P, 0) + m.worldEye;
  sample.normal = lane(s.N, 0);
  sample.terms = {lane(s.terms.ambient, 0), lane(s.terms.diffuse, 0), lane(s.terms.specular, 0)};
  sample.triangle = s.triangle[0];
  sample.barycentric = lane(s.barycentric, 0);
  sample.moved = s.moved & 1u, sample.unresolved = s.unresolved & 1u, sample.outside = s.outside & 1u,
  sample.leak = s.leak & 1u;
  return sample;
}

ReferenceResult Reference::render(scene::Image reuse) const {
  return scene::dispatchLighting(impl_->features,
                                 [&](auto kernel) { return impl_->renderWith(kernel, std::move(reuse)); });
}

std::size_t Reference::trace() const {
  const Impl& m = *impl_;
  const scene::Camera::PrimaryRays rays = m.scene.camera.primaryRays();
  tbb::combinable<std::size_t> hits;
  TileHits tileHits(std::size_t(kTile) * kTile);
  m.arena->execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, m.tileCount(), 1), [&](const tbb::blocked_range<int>& tiles) {
      PrimaryHit* out = tileHits.local().data();
      std::size_t& n = hits.local();
      scene::runAt(m.isa, [&] {
        for (int tile = tiles.begin(); tile < tiles.end(); ++tile)
          for (int k = 0, written = m.traceTile(rays, tile, out); k < written; ++k)
            n += out[k].triangleObject != kNoObject || out[k].analyticObject != kNoObject;
      });
    });
  });
  return hits.combine(std::plus<>());
}

std::size_t Reference::rayCount() const { return impl_->rect.area(); }

ReferenceResult renderReference(const scene::Scene& scene, const ReferenceOptions& options) {
  return Reference(scene, options).render();
}

}  // namespace valo::reference
