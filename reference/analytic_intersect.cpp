#include "reference/analytic_intersect.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace valo::reference {
namespace {

using Lanes = scene::Lanes<double>;
using Mask = scene::LaneMask<double>;

// Roots of a t^2 + 2 b t + c = 0 given its discriminant b^2 - a c >= 0, smallest first, with the
// cancellation-free pairing q = -(b + sign(b) sqrt(disc)): t0 = c / q, t1 = q / a
// (Press et al., Numerical Recipes, 5.6).
std::array<double, 2> quadraticRoots(double a, double b, double c, double disc) {
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double t0 = q / a, t1 = q != 0 ? c / q : -b / a;
  if (t0 > t1) std::swap(t0, t1);
  return {t0, t1};
}

// The torus' implicit function in its axis frame (ring around +y), on the ray point p:
// g = (rho - R)^2 + y^2 - r^2 with rho = |(x, z)|. It has the sign of the quartic
// (|p|^2 + R^2 - r^2)^2 - 4 R^2 rho^2, which is g times (rho + R)^2 + y^2 - r^2 > 0, but no
// cancellation between large terms near the surface.
double torusImplicit(const glm::dvec3& p, double R, double r) {
  const double rho = std::sqrt(p.x * p.x + p.z * p.z);
  return (rho - R) * (rho - R) + p.y * p.y - r * r;
}

// The root of a continuous f in [a, b] where f(a), f(b) have opposite signs: the Illinois
// variant of regula falsi (Dowell and Jarratt 1971), superlinear and always bracketed.
template <typename F>
double bracketedRoot(const F& f, double a, double b, double fa, double fb) {
  int side = 0;
  for (int i = 0; i < 200 && b - a > 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b));
       ++i) {
    double c = (a * fb - b * fa) / (fb - fa);
    if (!(c > a && c < b)) c = 0.5 * (a + b);
    const double fc = f(c);
    if (fc == 0) return c;
    if ((fc > 0) == (fb > 0)) {
      b = c, fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c, fa = fc;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

// The real roots in (lo, hi) of the polynomial with coefficients c[0] + c[1] s + ... (degree
// N - 1), found by splitting the interval at the roots of its derivative, so each piece is
// monotone and holds at most one root.
template <std::size_t N>
int polynomialRoots(const std::array<double, N>& c, double lo, double hi, double* roots) {
  const auto eval = [&](double s) {
    double v = c[N - 1];
    for (std::size_t i = N - 1; i-- > 0;) v = v * s + c[i];
    return v;
  };
  double splits[N + 1];
  int n = 0;
  splits[n++] = lo;
  if constexpr (N == 3) {
    // Linear derivative.
    if (c[2] != 0) {
      const double s = -c[1] / (2 * c[2]);
      if (s > lo && s < hi) splits[n++] = s;
    }
  } else {
    std::array<double, N - 1> d;
    for (std::size_t i = 1; i < N; ++i) d[i - 1] = double(i) * c[i];
    double inner[N];
    const int m = polynomialRoots(d, lo, hi, inner);
    for (int i = 0; i < m; ++i) splits[n++] = inner[i];
  }
  splits[n++] = hi;
  int count = 0;
  for (int i = 0; i + 1 < n; ++i) {
    const double a = splits[i], b = splits[i + 1], fa = eval(a), fb = eval(b);
    if (fa == 0)
      roots[count++] = a;
    else if ((fa < 0) != (fb < 0) && fb != 0)
      roots[count++] = bracketedRoot(eval, a, b, fa, fb);
  }
  return count;
}

}  // namespace

std::optional<double> intersect(const scene::Sphere& s, const Ray& ray, double tMin, double tMax, CullMode cull) {
  const LaneHits<> h = intersectLanes(s, ray.origin, scene::splat(ray.direction), tMin, Lanes{} + tMax, cull);
  return h.hit[0] ? std::optional(h.t[0]) : std::nullopt;
}

std::optional<double> intersect(const scene::Plane& p, const Ray& ray, double tMin, double tMax, CullMode cull) {
  const LaneHits<> h = intersectLanes(p, ray.origin, scene::splat(ray.direction), tMin, Lanes{} + tMax, cull);
  return h.hit[0] ? std::optional(h.t[0]) : std::nullopt;
}

std::optional<double> intersect(const scene::Torus& torus, const Ray& ray, double tMin, double tMax, CullMode cull) {
  const double R = torus.majorRadius, r = torus.minorRadius;
  // Into the axis frame (ring around +y, centred at the origin).
  const scene::AxisFrame f = scene::axisFrame(torus.axis);
  const glm::dmat3 axisFromObject = glm::transpose(glm::dmat3(f.u, f.n, f.w));
  const glm::dvec3 o = axisFromObject * (ray.origin - torus.center);
  const double length = glm::length(ray.direction);
  const glm::dvec3 e = axisFromObject * ray.direction / length;  // unit; distance s = t * length

  // Only the stretch inside the bounding sphere (radius R + r) can hit. Starting the polynomial
  // there keeps its coefficients small, which is what makes the quartic well conditioned.
  const auto span = [&]() -> std::optional<std::array<double, 2>> {
    const double b = glm::dot(o, e), c = glm::dot(o, o) - (R + r) * (R + r);
    const glm::dvec3 closest = o - b * e;
    const double disc = (R + r) * (R + r) - glm::dot(closest, closest);
    if (disc < 0) return std::nullopt;
    return quadraticRoots(1.0, b, c, disc);
  }();
  if (!span) return std::nullopt;
  const double s0 = std::max((*span)[0], tMin * length), s1 = std::min((*span)[1], tMax * length);
  if (!(s0 < s1)) return std::nullopt;

  // f(s) = (s^2 + 2 m s + k)^2 - 4 R^2 (A s^2 + 2 B s + C) at q = p + s e, p the entry point.
  const glm::dvec3 p = o + s0 * e;
  const double k = glm::dot(p, p) + R * R - r * r, m = glm::dot(p, e);
  const double A = e.x * e.x + e.z * e.z, B = p.x * e.x + p.z * e.z, C = p.x * p.x + p.z * p.z;
  const std::array<double, 5> quartic = {k * k - 4 * R * R * C, 4 * m * k - 8 * R * R * B,
                                         4 * m * m + 2 * k - 4 * R * R * A, 4 * m, 1};
  // Split [0, s1 - s0] at the quartic's extrema; decide each sign change with the well
  // conditioned implicit function, and refine the first root on it.
  std::array<double, 4> derivative = {quartic[1], 2 * quartic[2], 3 * quartic[3], 4 * quartic[4]};
  double extrema[4];
  const int count = polynomialRoots(derivative, 0.0, s1 - s0, extrema);
  const auto g = [&](double s) { return torusImplicit(p + s * e, R, r); };
  // g falls through 0 where the ray enters the tube (the front) and rises where it leaves.
  const auto visible = [&](bool entering) { return cull == CullMode::None || entering == (cull == CullMode::Back); };
  double a = 0, ga = g(0);
  for (int i = 0; i <= count; ++i) {
    const double b = i < count ? extrema[i] : s1 - s0, gb = g(b);
    if (ga == 0 && a > 0) {
      if (visible(gb < 0)) return (s0 + a) / length;
    } else if ((ga < 0) != (gb < 0) && visible(ga > 0)) {
      return (s0 + bracketedRoot(g, a, b, ga, gb)) / length;
    }
    a = b, ga = gb;
  }
  return std::nullopt;
}

template <int W>
scene::Vec3L<double, W> normalAt(const scene::Sphere& s, const scene::Vec3L<double, W>& p) {
  return p - scene::splat<double, W>(s.center);
}

template <int W>
scene::Vec3L<double, W> normalAt(const scene::Plane& plane, const scene::Vec3L<double, W>&) {
  return scene::splat<double, W>(plane.normal);
}

template <int W>
scene::Vec3L<double, W> normalAt(const scene::Torus& t, const scene::Vec3L<double, W>& p) {
  // Away from the nearest point of the core circle.
  const scene::Vec3L<double, W> q = p - scene::splat<double, W>(t.center), axis = scene::splat<double, W>(t.axis);
  const scene::Vec3L<double, W> inPlane = q - axis * dot(q, axis);
  return q - normalize(inPlane) * (scene::Lanes<double, W>{} + t.majorRadius);
}

template scene::Vec3L<double, 8> normalAt(const scene::Sphere&, const scene::Vec3L<double, 8>&);
template scene::Vec3L<double, 8> normalAt(const scene::Plane&, const scene::Vec3L<double, 8>&);
template scene::Vec3L<double, 8> normalAt(const scene::Torus&, const scene::Vec3L<double, 8>&);
template scene::Vec3L<double, 4> normalAt(const scene::Sphere&, const scene::Vec3L<double, 4>&);
template scene::Vec3L<double, 4> normalAt(const scene::Plane&, const scene::Vec3L<double, 4>&);
template scene::Vec3L<double, 4> normalAt(const scene::Torus&, const scene::Vec3L<double, 4>&);

scene::Bounds boundsOf(const scene::Sphere& s) { return {s.center - s.radius, s.center + s.radius}; }

scene::Bounds boundsOf(const scene::Plane& p) {
  const scene::AxisFrame f = scene::axisFrame(p.normal);
  scene::Bounds b;
  for (double su : {-0.5, 0.5})
    for (double sw : {-0.5, 0.5}) b.extend(p.center + su * p.size.x * f.u + sw * p.size.y * f.w);
  return b;
}

scene::Bounds boundsOf(const scene::Torus& t) {
  // Exact per axis: the ring's extent along world axis i is R sqrt(1 - a_i^2), plus r.
  const glm::dvec3 a = t.axis;
  const glm::dvec3 half = t.majorRadius * glm::sqrt(glm::max(glm::dvec3(0), 1.0 - a * a)) + t.minorRadius;
  return {t.center - half, t.center + half};
}

}  // namespace valo::reference
