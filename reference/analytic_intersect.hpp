#pragma once
// Closed-form ray intersections with the analytic shapes, in double precision and in the shape's
// own space. These decide the reference's `exact` surface; no Embree here, so they are testable on
// their own.

#include <optional>

#include <glm/glm.hpp>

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
// ray), Front only those out of it, None every crossing.
using scene::CullMode;
std::optional<double> intersect(const scene::Sphere& sphere, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);
std::optional<double> intersect(const scene::Plane& plane, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);
std::optional<double> intersect(const scene::Torus& torus, const Ray& ray, double tMin, double tMax,
                                CullMode cull = CullMode::None);

// kLanes rays from one origin at once: lane k's t is what intersect() returns for ray k, from the
// same operations lane by lane (intersect() is lane 0 of it); `hit` is set where it found one.
struct LaneHits {
  scene::Lanes<double> t;
  scene::LaneMask<double> hit;
};
LaneHits intersectLanes(const scene::Sphere& sphere, const glm::dvec3& origin, const scene::Vec3L<double>& direction,
                        double tMin, scene::Lanes<double> tMax, CullMode cull = CullMode::None);
LaneHits intersectLanes(const scene::Plane& plane, const glm::dvec3& origin, const scene::Vec3L<double>& direction,
                        double tMin, scene::Lanes<double> tMax, CullMode cull = CullMode::None);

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

}  // namespace valo::reference
