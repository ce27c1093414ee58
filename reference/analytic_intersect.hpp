#pragma once
// Closed-form ray intersections with the analytic shapes, in double precision and in the shape's
// own space. These decide the reference's `exact` surface; no Embree here, so they are testable on
// their own.

#include <optional>
#include <type_traits>
#include <variant>

#include <glm/glm.hpp>

#include "reference/analytic_lanes.hpp"
#include "scene/lanes.hpp"
#include "scene/shape.hpp"
#include "scene/visibility.hpp"

namespace valo::reference {

// A ray origin + t * direction; the direction need not be unit length, and t is in its units.
struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;
};

// The smallest t in (tMin, tMax) where the ray meets a visible side of the shape, or nullopt.
// `cull` Back keeps only the crossings into the shape (its front: the outward normal faces the
// ray), Front only those out of it, None every crossing. The lane forms for kLanes rays at once
// are in reference/analytic_lanes.hpp.
std::optional<double> intersect(const scene::Sphere& sphere, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);
std::optional<double> intersect(const scene::Plane& plane, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);
std::optional<double> intersect(const scene::Torus& torus, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);

// The outward normal at W points on the shape (W = kLanes or half of it), of any length: the
// caller normalizes it once it is in world space (which a normal's length does not change), so
// it is not normalized twice.
template <int W>
scene::Vec3L<double, W> normalAt(const scene::Sphere& sphere, const scene::Vec3L<double, W>& p);
template <int W>
scene::Vec3L<double, W> normalAt(const scene::Plane& plane, const scene::Vec3L<double, W>& p);
template <int W>
scene::Vec3L<double, W> normalAt(const scene::Torus& torus, const scene::Vec3L<double, W>& p);

// An axis-aligned box that contains the shape.
scene::Bounds boundsOf(const scene::Sphere& sphere);
scene::Bounds boundsOf(const scene::Plane& plane);
scene::Bounds boundsOf(const scene::Torus& torus);

// An analytic shape placed in the world by its object's transform.
struct PlacedShape {
  const scene::Shape* shape;  // a Sphere, Plane or Torus, owned by the scene
  glm::dmat4 objectFromWorld{1};
  glm::dmat3 objectFromWorldLinear{1};  // its linear part, for directions
  // Which side is visible. A transform of positive scales keeps the sign of d . n (the normal
  // maps with the inverse transpose), so the side is decided in object space.
  CullMode cull = CullMode::None;

  PlacedShape(const scene::Shape& s, const glm::dmat4& m, CullMode c)
      : shape(&s), objectFromWorld(m), objectFromWorldLinear(m), cull(c) {}

  glm::dvec3 localPoint(const glm::dvec3& p) const { return glm::dvec3(objectFromWorld * glm::dvec4(p, 1.0)); }

  // For W world-space rays, the smallest world-space t in (tMin, tMax) where each meets the
  // shape. Affine maps keep the ray parameter, so the object-space solution is the world-space t.
  // The caller passes the rays' shared origin already in object space (localPoint).
  template <int W>
  LaneHits<W> intersect(const glm::dvec3& localOrigin, const scene::Vec3L<double, W>& worldDirection, double tMin,
                        scene::Lanes<double, W> tMax) const;
};

// Inline, as the lane kernels it calls (reference/analytic_lanes.hpp). Where a vector of W
// doubles is split into two registers (scene::kSplitLanes: kLanes on AVX2), each half is
// intersected on its own: the chain of divisions and a square root then stays in registers,
// where GCC 12 moved the split vectors' lanes through memory (docs/performance.md,
// "Instruction sets").
template <int W>
[[gnu::always_inline]] inline LaneHits<W> PlacedShape::intersect(const glm::dvec3& localOrigin,
                                                                 const scene::Vec3L<double, W>& worldDirection,
                                                                 double tMin, scene::Lanes<double, W> tMax) const {
  if constexpr (scene::kSplitLanes<scene::Lanes<double, W>>) {
    const LaneHits<W / 2> low = intersect(localOrigin, scene::lowHalf(worldDirection), tMin, scene::lowHalf(tMax));
    const LaneHits<W / 2> high = intersect(localOrigin, scene::highHalf(worldDirection), tMin, scene::highHalf(tMax));
    return {scene::joinHalves(low.t, high.t), scene::joinHalves(low.hit, high.hit)};
  } else {
    const scene::Vec3L<double, W> d = objectFromWorldLinear * worldDirection;
    return std::visit(
        [&](const auto& s) -> LaneHits<W> {
          using S = std::decay_t<decltype(s)>;
          if constexpr (requires { intersectLanes(s, localOrigin, d, tMin, tMax, cull); }) {
            return intersectLanes(s, localOrigin, d, tMin, tMax, cull);
          } else {
            LaneHits<W> h{tMax, scene::LaneMask<double, W>{}};
            if constexpr (!std::is_same_v<S, scene::MeshShape>)  // meshes are triangles, never placed shapes
              for (int k = 0; k < W; ++k)
                if (const auto t =
                        reference::intersect(s, Ray{localOrigin, {d.x[k], d.y[k], d.z[k]}}, tMin, tMax[k], cull))
                  h.t[k] = *t, h.hit[k] = -1;
            return h;
          }
        },
        *shape);
  }
}

}  // namespace valo::reference
