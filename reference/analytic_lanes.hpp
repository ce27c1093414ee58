#pragma once
// The analytic shapes' intersections for W rays at once (kLanes, or half of them where a vector
// of kLanes doubles is split: reference/analytic_intersect.hpp), in double precision and in the
// shape's own space. Inline and always inlined: they are compiled at the instruction-set level of
// the loop that calls them (scene/isa.hpp's runAt), where a portable build's x86-64-v3 and v4
// loops would otherwise call its x86-64-v2 copy. That copy was a third of the hit stage of the
// exact sphere's frame at v4 (docs/performance.md, "Instruction sets").

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

#include "scene/lanes.hpp"
#include "scene/shape.hpp"
#include "scene/visibility.hpp"

namespace valo::reference {

using scene::CullMode;

// W rays from one origin at once: lane k's t is what intersect() (analytic_intersect.hpp)
// returns for ray k, from the same operations lane by lane (intersect() is lane 0 of it); `hit`
// is set where it found one.
template <int W = scene::kLanes>
struct LaneHits {
  scene::Lanes<double, W> t;
  scene::LaneMask<double, W> hit;
};

template <int W>
[[gnu::always_inline]] inline LaneHits<W> intersectLanes(const scene::Sphere& s, const glm::dvec3& origin,
                                                         const scene::Vec3L<double, W>& d, double tMin,
                                                         scene::Lanes<double, W> tMax, CullMode cull = CullMode::None) {
  using Lanes = scene::Lanes<double, W>;
  using Mask = scene::LaneMask<double, W>;
  // Haines et al., "Precision Improvements for Ray/Sphere Intersection" (Ray Tracing Gems, 2019):
  // b^2 - a c = a (r^2 - |f - (b / a) d|^2) with f = o - centre, b = f.d, which avoids the
  // cancellation of b^2 - a c for rays that pass far from the centre or graze the sphere.
  const scene::Vec3L<double, W> f = scene::splat<double, W>(origin - s.center);
  const Lanes a = dot(d, d), b = dot(f, d), c = dot(f, f) - s.radius * s.radius;
  const Lanes ba = b / a;
  const scene::Vec3L<double, W> closest = f - d * ba;
  const Lanes disc = a * (s.radius * s.radius - dot(closest, closest));
  // The roots from the cancellation-free pairing q = -(b + sign(b) sqrt(disc)): q / a and c / q
  // (Press et al., Numerical Recipes, 5.6), then ordered. sign(b) is b's sign bit, as copysign
  // takes it.
  const Mask sign = Mask(b) & std::numeric_limits<std::int64_t>::min();
  const Lanes q = -(b + Lanes(Mask(scene::sqrtLanes(disc)) | sign));
  const Lanes r0 = q / a, r1 = scene::choose(scene::notEqual(q, 0.0), c / q, -ba);  // -b / a
  const Mask swap = scene::greater(r0, r1);
  const Lanes t0 = scene::choose(swap, r1, r0), t1 = scene::choose(swap, r0, r1);
  const Mask in0 = scene::greater(t0, tMin) & scene::less(t0, tMax);
  const Mask in1 = scene::greater(t1, tMin) & scene::less(t1, tMax), real = scene::greaterEqual(disc, 0.0);
  // The ray enters the sphere at t0 (its front) and leaves it at t1 (its back).
  if (cull == CullMode::Back) return {t0, real & in0};
  if (cull == CullMode::Front) return {t1, real & in1};
  return {scene::choose(in0, t0, t1), real & (in0 | in1)};
}

template <int W>
[[gnu::always_inline]] inline LaneHits<W> intersectLanes(const scene::Plane& p, const glm::dvec3& origin,
                                                         const scene::Vec3L<double, W>& d, double tMin,
                                                         scene::Lanes<double, W> tMax, CullMode cull = CullMode::None) {
  using Lanes = scene::Lanes<double, W>;
  using Mask = scene::LaneMask<double, W>;
  const Lanes denom = dot(d, scene::splat<double, W>(p.normal));
  const glm::dvec3 toCenter = p.center - origin;
  const Lanes t = glm::dot(toCenter, p.normal) / denom;
  const scene::AxisFrame f = scene::axisFrame(p.normal);
  const scene::Vec3L<double, W> offset = d * t - scene::splat<double, W>(toCenter);  // hit - centre
  const Lanes u = dot(offset, scene::splat<double, W>(f.u)), w = dot(offset, scene::splat<double, W>(f.w));
  const auto abs = [](Lanes v) { return scene::choose(scene::less(v, 0.0), -v, v); };
  const Mask inside = scene::lessEqual(abs(u), 0.5 * p.size.x) & scene::lessEqual(abs(w), 0.5 * p.size.y);
  // The front is the side the normal points to: the ray meets it where d . n < 0.
  const Mask side = cull == CullMode::Back    ? scene::less(denom, 0.0)
                    : cull == CullMode::Front ? scene::greater(denom, 0.0)
                                              : scene::notEqual(denom, 0.0);
  return {t, side & scene::greater(t, tMin) & scene::less(t, tMax) & inside};
}

}  // namespace valo::reference
