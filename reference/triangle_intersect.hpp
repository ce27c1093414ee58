#pragma once
// Ray-triangle intersection in double (Moller and Trumbore, "Fast, minimum storage ray-triangle
// intersection", JGT 1997), used to recompute Embree's float hits from the double ray.

#include <glm/glm.hpp>

#include "reference/analytic_intersect.hpp"

namespace valo::reference {

struct TriangleHit {
  double t = 0;
  glm::dvec3 barycentric{0};  // weights of the corners a, b, c; all >= 0 inside the triangle
  bool hit = false;           // the ray's line meets the triangle's plane (det != 0)

  bool inside() const { return hit && barycentric.x >= 0 && barycentric.y >= 0 && barycentric.z >= 0; }
  bool strictlyInside() const { return hit && barycentric.x > 0 && barycentric.y > 0 && barycentric.z > 0; }
};

inline TriangleHit intersectTriangle(const Ray& ray, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a;
  const glm::dvec3 p = glm::cross(ray.direction, e2);
  const double det = glm::dot(e1, p);
  TriangleHit h;
  if (det == 0 || !std::isfinite(det)) return h;
  const double inv = 1.0 / det;
  const glm::dvec3 s = ray.origin - a;
  const double u = glm::dot(s, p) * inv;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(ray.direction, q) * inv;
  h.t = glm::dot(e2, q) * inv;
  h.barycentric = {1.0 - u - v, u, v};
  h.hit = true;
  return h;
}

// intersectTriangle for kLanes rays from one origin, each against its own triangle, with the same
// operations lane by lane: lane k is what intersectTriangle returns for ray k and triangle k.
struct TriangleHitLanes {
  scene::Lanes<double> t;
  scene::Vec3L<double> barycentric;
  scene::LaneMask<double> hit;

  scene::LaneMask<double> strictlyInside() const {
    return hit & scene::greater(barycentric.x, 0.0) & scene::greater(barycentric.y, 0.0) &
           scene::greater(barycentric.z, 0.0);
  }
  scene::LaneMask<double> inside() const {
    return hit & scene::greaterEqual(barycentric.x, 0.0) & scene::greaterEqual(barycentric.y, 0.0) &
           scene::greaterEqual(barycentric.z, 0.0);
  }
};

inline TriangleHitLanes intersectTriangleLanes(const glm::dvec3& origin, const scene::Vec3L<double>& direction,
                                               const scene::Vec3L<double>& a, const scene::Vec3L<double>& b,
                                               const scene::Vec3L<double>& c) {
  const scene::Vec3L<double> e1 = b - a, e2 = c - a;
  const scene::Vec3L<double> p = cross(direction, e2);
  const scene::Lanes<double> det = dot(e1, p);
  const scene::Lanes<double> inv = 1.0 / det;
  const scene::Vec3L<double> s = scene::splat(origin) - a;
  const scene::Lanes<double> u = dot(s, p) * inv;
  const scene::Vec3L<double> q = cross(s, e1);
  const scene::Lanes<double> v = dot(direction, q) * inv;
  // det != 0 and finite (det - det is 0 exactly for finite det, NaN otherwise); where it is not,
  // t and the barycentrics are 0, as intersectTriangle leaves them.
  const scene::LaneMask<double> hit = scene::notEqual(det, 0.0) & scene::equal(det - det, 0.0);
  const scene::Lanes<double> none{};
  return {scene::choose(hit, dot(e2, q) * inv, none),
          scene::select<double, scene::kLanes>(hit, {(1.0 - u) - v, u, v}, {none, none, none}), hit};
}

}  // namespace valo::reference
