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

// The outward normal at kLanes points on the shape, of any length: the caller normalizes it once
// it is in world space (which a normal's length does not change), so it is not normalized twice.
scene::Vec3L<double> normalAt(const scene::Sphere& sphere, const scene::Vec3L<double>& p);
scene::Vec3L<double> normalAt(const scene::Plane& plane, const scene::Vec3L<double>& p);
scene::Vec3L<double> normalAt(const scene::Torus& torus, const scene::Vec3L<double>& p);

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

  // For kLanes world-space rays, the smallest world-space t in (tMin, tMax) where each meets the
  // shape. Affine maps keep the ray parameter, so the object-space solution is the world-space t.
  // The caller passes the rays' shared origin already in object space (localPoint).
  LaneHits intersect(const glm::dvec3& localOrigin, const scene::Vec3L<double>& worldDirection, double tMin,
                     scene::Lanes<double> tMax) const;
};

// Inline, as the lane kernels it calls (reference/analytic_lanes.hpp).
[[gnu::always_inline]] inline LaneHits PlacedShape::intersect(const glm::dvec3& localOrigin,
                                                              const scene::Vec3L<double>& worldDirection, double tMin,
                                                              scene::Lanes<double> tMax) const {
  const scene::Vec3L<double> d = objectFromWorldLinear * worldDirection;
  return std::visit(
      [&](const auto& s) -> LaneHits {
        using S = std::decay_t<decltype(s)>;
        if constexpr (requires { intersectLanes(s, localOrigin, d, tMin, tMax, cull); }) {
          return intersectLanes(s, localOrigin, d, tMin, tMax, cull);
        } else {
          LaneHits h{tMax, scene::LaneMask<double>{}};
          if constexpr (!std::is_same_v<S, scene::MeshShape>)  // meshes are triangles, never placed shapes
            for (int k = 0; k < scene::kLanes; ++k)
              if (const auto t =
                      reference::intersect(s, Ray{localOrigin, {d.x[k], d.y[k], d.z[k]}}, tMin, tMax[k], cull))
                h.t[k] = *t, h.hit[k] = -1;
          return h;
        }
      },
      *shape);
}

}  // namespace valo::reference
