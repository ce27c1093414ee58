#include "scene/tessellation.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include <fmt/format.h>

namespace valo::scene {
namespace {

constexpr double kPi = std::numbers::pi;

// Appends a vertex computed in double and rounded once to float.
std::uint32_t addVertex(Mesh& m, const glm::dvec3& p, const glm::dvec3& n) {
  m.positions.emplace_back(p);
  m.normals.emplace_back(n);
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

}  // namespace

Mesh tessellate(const Sphere& s, const UvSphereTessellation& t) {
  // Direction at polar angle phi (from +y) and azimuth theta: (sin phi cos theta, cos phi,
  // sin phi sin theta). Its partials satisfy d/dtheta x d/dphi = outward normal, so a triangle
  // (p, p + dtheta, p + dphi) is counter-clockwise seen from outside.
  Mesh m;
  const auto dir = [&](int ring, int seg) {
    const double phi = kPi * ring / t.rings, theta = 2 * kPi * (seg % t.segments) / t.segments;
    return glm::dvec3(std::sin(phi) * std::cos(theta), std::cos(phi), std::sin(phi) * std::sin(theta));
  };
  const std::uint32_t top = addVertex(m, s.center + s.radius * glm::dvec3(0, 1, 0), {0, 1, 0});
  for (int r = 1; r < t.rings; ++r)
    for (int k = 0; k < t.segments; ++k) {
      const glm::dvec3 d = dir(r, k);
      addVertex(m, s.center + s.radius * d, d);
    }
  const std::uint32_t bottom = addVertex(m, s.center + s.radius * glm::dvec3(0, -1, 0), {0, -1, 0});
  // The seam at theta = 0 shares its vertices (no texture coordinates to split for), so the
  // mesh is closed.
  const auto v = [&](int ring, int seg) {
    return static_cast<std::uint32_t>(1 + (ring - 1) * t.segments + seg % t.segments);
  };
  for (int k = 0; k < t.segments; ++k) m.triangles.emplace_back(top, v(1, k + 1), v(1, k));
  for (int r = 1; r + 1 < t.rings; ++r)
    for (int k = 0; k < t.segments; ++k) {
      m.triangles.emplace_back(v(r, k), v(r, k + 1), v(r + 1, k));
      m.triangles.emplace_back(v(r, k + 1), v(r + 1, k + 1), v(r + 1, k));
    }
  for (int k = 0; k < t.segments; ++k) m.triangles.emplace_back(v(t.rings - 1, k), v(t.rings - 1, k + 1), bottom);
  m.closed = true;
  return m;
}

Mesh tessellate(const Sphere& s, const IcosphereTessellation& t) {
  // The regular icosahedron on (0, +-1, +-g), (+-1, +-g, 0), (+-g, 0, +-1), g the golden ratio.
  const double g = std::numbers::phi;
  std::vector<glm::dvec3> dirs = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                  {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (glm::dvec3& d : dirs) d = glm::normalize(d);
  std::vector<glm::uvec3> faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                   {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                   {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < t.subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto [it, inserted] = midpoints.try_emplace(key, static_cast<std::uint32_t>(dirs.size()));
      if (inserted) dirs.push_back(glm::normalize(dirs[a] + dirs[b]));
      return it->second;
    };
    std::vector<glm::uvec3> next;
    next.reserve(faces.size() * 4);
    for (const glm::uvec3& f : faces) {
      const std::uint32_t ab = midpoint(f.x, f.y), bc = midpoint(f.y, f.z), ca = midpoint(f.z, f.x);
      next.emplace_back(f.x, ab, ca);
      next.emplace_back(f.y, bc, ab);
      next.emplace_back(f.z, ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    faces = std::move(next);
  }
  Mesh m;
  for (const glm::dvec3& d : dirs) addVertex(m, s.center + s.radius * d, d);
  m.triangles = std::move(faces);
  m.closed = true;
  return m;
}

Mesh tessellate(const Torus& torus, const TorusTessellation& t) {
  // Around the object-space y axis: p(theta, phi) = ((R + r cos phi) cos theta, r sin phi,
  // (R + r cos phi) sin theta), normal (cos phi cos theta, sin phi, cos phi sin theta). Here
  // d/dphi x d/dtheta is the outward normal, so (p, p + dphi, p + dtheta) is counter-clockwise.
  const AxisFrame f = axisFrame(torus.axis);
  const glm::dmat3 worldFromAxis(f.u, f.n, f.w);
  Mesh m;
  for (int i = 0; i < t.major; ++i)
    for (int j = 0; j < t.minor; ++j) {
      const double theta = 2 * kPi * i / t.major, phi = 2 * kPi * j / t.minor;
      const glm::dvec3 n(std::cos(phi) * std::cos(theta), std::sin(phi), std::cos(phi) * std::sin(theta));
      const glm::dvec3 ring(std::cos(theta), 0, std::sin(theta));
      addVertex(m, torus.center + worldFromAxis * (torus.majorRadius * ring + torus.minorRadius * n),
                worldFromAxis * n);
    }
  const auto v = [&](int i, int j) { return static_cast<std::uint32_t>((i % t.major) * t.minor + j % t.minor); };
  for (int i = 0; i < t.major; ++i)
    for (int j = 0; j < t.minor; ++j) {
      m.triangles.emplace_back(v(i, j), v(i, j + 1), v(i + 1, j));
      m.triangles.emplace_back(v(i + 1, j), v(i, j + 1), v(i + 1, j + 1));
    }
  m.closed = true;
  return m;
}

Mesh tessellate(const Plane& plane, const PlaneTessellation& t) {
  const AxisFrame f = axisFrame(plane.normal);
  Mesh m;
  const int n = t.segments;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double s = double(i) / n - 0.5, r = double(j) / n - 0.5;
      addVertex(m, plane.center + s * plane.size.x * f.u + r * plane.size.y * f.w, f.n);
    }
  // w x u = n, so (p, p + w, p + u) is counter-clockwise seen from the normal's side.
  const auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.emplace_back(v(i, j), v(i, j + 1), v(i + 1, j));
      m.triangles.emplace_back(v(i + 1, j), v(i, j + 1), v(i + 1, j + 1));
    }
  m.closed = false;
  return m;
}

Tessellation defaultTessellation(const Shape& shape) {
  switch (shape.index()) {
    case 0:
      return UvSphereTessellation{};
    case 1:
      return PlaneTessellation{};
    case 2:
      return TorusTessellation{};
    default:
      return std::monostate{};
  }
}

Tessellation tessellationForSegments(const Shape& shape, int n) {
  switch (shape.index()) {
    case 0:
      return UvSphereTessellation{n, std::max(2, n / 2)};
    case 1:
      return PlaneTessellation{n};
    case 2:
      return TorusTessellation{n, std::max(3, n / 2)};
    default:
      return std::monostate{};
  }
}

long long triangleCount(const Tessellation& t) {
  struct {
    long long operator()(std::monostate) const { return 0; }
    long long operator()(const UvSphereTessellation& u) const { return 2ll * u.segments * (u.rings - 1); }
    long long operator()(const IcosphereTessellation& i) const { return 20ll << (2 * i.subdivisions); }
    long long operator()(const TorusTessellation& r) const { return 2ll * r.major * r.minor; }
    long long operator()(const PlaneTessellation& p) const { return 2ll * p.segments * p.segments; }
  } visitor;
  return std::visit(visitor, t);
}

std::string describe(const Tessellation& t) {
  struct {
    std::string operator()(std::monostate) const { return "as imported"; }
    std::string operator()(const UvSphereTessellation& u) const { return fmt::format("UV {}x{}", u.segments, u.rings); }
    std::string operator()(const IcosphereTessellation& i) const {
      return fmt::format("icosphere level {}", i.subdivisions);
    }
    std::string operator()(const TorusTessellation& r) const { return fmt::format("torus {}x{}", r.major, r.minor); }
    std::string operator()(const PlaneTessellation& p) const {
      return fmt::format("grid {}x{}", p.segments, p.segments);
    }
  } visitor;
  return std::visit(visitor, t);
}

}  // namespace valo::scene
