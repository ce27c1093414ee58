#pragma once
// The Embree scene of a valo scene: the only code that includes Embree. Embree decides which
// primitive each primary ray hits; triangles are intersected by Embree in float, analytic shapes
// by valo's closed forms in double from the double-precision ray (user geometry).

#include <cstdint>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "reference/analytic_intersect.hpp"
#include "scene/isa.hpp"
#include "scene/mesh.hpp"

namespace valo::reference {

struct TriangleGeometry {
  const scene::Mesh* mesh;  // world space; must outlive the EmbreeScene
  // Back or Front: a filter function rejects the hits on the culled side, decided in double from
  // the triangle's corners and the double ray, and traversal goes on to the next surface.
  CullMode cull = CullMode::None;
};

struct AnalyticGeometry {
  PlacedShape shape;
  scene::Bounds bounds;  // world space
};

using Geometry = std::variant<TriangleGeometry, AnalyticGeometry>;

constexpr std::uint32_t kNoObject = 0xffffffffu;

// What a primary ray hit: Embree's nearest triangle (float) and, decided in double, the nearest
// analytic shape. Either may be absent; when both are present the caller compares them in double.
struct PrimaryHit {
  std::uint32_t triangleObject = kNoObject;
  std::uint32_t triangle = 0;
  std::uint32_t analyticObject = kNoObject;
  double analyticT = 0;
};

// Rays of one packet: a shared origin and interval [tMin, tMax], a double direction per ray, held
// kLanes to a vector so that they convert to Embree's float packet, and reach the analytic
// shapes' intersection, a vector at a time. Ray k is direction[k / kLanes], lane k % kLanes.
struct RayPacket {
  static constexpr int kSize = 16;
  static constexpr int kVectors = kSize / scene::kLanes;
  glm::dvec3 origin;
  double tMin, tMax;
  scene::Vec3L<double> direction[kVectors];
  std::uint32_t active = 0;  // bit k: ray k is cast
};

class EmbreeScene {
 public:
  // Geometry i is valo object i. Builds the BVH (robust, medium quality); throws on an Embree error.
  // Embree's own kernels are capped at `isa`'s (SSE4.2 at x86-64-v2, AVX2 at v3, and in a
  // native build the target's), so that a capped run traces as a machine of that level would.
  explicit EmbreeScene(std::vector<Geometry> geometries, scene::Isa isa = scene::Isa::Native);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // A 16-wide coherent packet (rtcIntersect16); hits[k] is ray k's (empty where it is inactive).
  // A scene of a few spheres and planes only is intersected without Embree (tracesDirectly).
  void trace(const RayPacket& packet, PrimaryHit* hits) const;
  bool tracesDirectly() const;
  // The widest ray packet Embree traverses natively at the level it is capped to: 4, 8 or 16 rays
  // (SSE, AVX2, AVX-512). A wider call is taken apart into packets of this width.
  int nativePacketWidth() const;
  // One ray at a time (rtcIntersect1): the naive baseline.
  void traceSingle(const glm::dvec3& origin, const glm::dvec3& direction, double tMin, double tMax,
                   PrimaryHit& hit) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace valo::reference
