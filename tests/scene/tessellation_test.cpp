// Tessellations are closed where the shape is, wound counter-clockwise seen from outside, lie on
// the shape and carry its exact normal: each checked against the shape's closed-form description.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "scene/mesh_topology.hpp"
#include "scene/tessellation.hpp"

namespace valo::scene {
namespace {

// The analytic outward normal at a point on the surface, and the point's distance from it.
struct Surface {
  std::function<glm::dvec3(const glm::dvec3&)> normal;
  std::function<double(const glm::dvec3&)> distance;
};

Surface sphereSurface(const Sphere& s) {
  return {[=](const glm::dvec3& p) { return glm::normalize(p - s.center); },
          [=](const glm::dvec3& p) { return std::abs(glm::length(p - s.center) - s.radius); }};
}

Surface torusSurface(const Torus& t) {
  // The nearest point of the core circle: the point's projection onto the plane normal to the
  // axis, scaled to the major radius.
  const auto core = [=](const glm::dvec3& p) {
    const glm::dvec3 q = p - t.center;
    return t.center + t.majorRadius * glm::normalize(q - glm::dot(q, t.axis) * t.axis);
  };
  return {[=](const glm::dvec3& p) { return glm::normalize(p - core(p)); },
          [=](const glm::dvec3& p) { return std::abs(glm::length(p - core(p)) - t.minorRadius); }};
}

void expectExactAndOutward(const Mesh& m, const Surface& s, double scale, const std::string& what) {
  ASSERT_EQ(m.positions.size(), m.normals.size()) << what;
  int bad = 0;
  for (std::size_t v = 0; v < m.positions.size() && bad < 5; ++v) {
    const glm::dvec3 p(m.positions[v]), n(m.normals[v]);
    if (s.distance(p) > 1e-6 * scale)
      ++bad, ADD_FAILURE() << what << ": vertex " << v << " is " << s.distance(p) << " off the surface";
    if (glm::length(n - s.normal(p)) > 1e-6)
      ++bad, ADD_FAILURE() << what << ": vertex " << v << " normal differs from the analytic one by "
                           << glm::length(n - s.normal(p));
  }
  for (std::size_t t = 0; t < m.triangles.size() && bad < 5; ++t) {
    const glm::dvec3 a(m.positions[m.triangles[t].x]), b(m.positions[m.triangles[t].y]),
        c(m.positions[m.triangles[t].z]);
    // Outward: the face normal points the way of the analytic normals at its corners (at the
    // centroid of a very coarse torus triangle the nearest surface normal can point elsewhere).
    const glm::dvec3 faceNormal = glm::cross(b - a, c - a);
    if (!(glm::dot(faceNormal, s.normal(a) + s.normal(b) + s.normal(c)) > 0))
      ++bad, ADD_FAILURE() << what << ": triangle " << t << " is not counter-clockwise seen from outside";
  }
}

TEST(Tessellation, UvSphereIsClosedExactAndOutward) {
  const Sphere s{{0.5, -1, 2}, 1.7};
  for (const auto& [segments, rings] : {std::pair{3, 2}, {8, 4}, {20, 10}, {64, 31}, {256, 128}}) {
    const Mesh m = tessellate(s, UvSphereTessellation{segments, rings});
    const std::string what = "UV " + std::to_string(segments) + "x" + std::to_string(rings);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * segments * (rings - 1))) << what;
    EXPECT_EQ(m.vertexCount(), std::size_t(2 + segments * (rings - 1))) << what;
    EXPECT_TRUE(analyzeTopology(m).closed()) << what;
    EXPECT_TRUE(m.closed) << what;
    expectExactAndOutward(m, sphereSurface(s), s.radius, what);
  }
}

TEST(Tessellation, IcosphereIsClosedExactAndOutward) {
  const Sphere s{{0, 0, 0}, 2};
  for (int level = 0; level <= 5; ++level) {
    const Mesh m = tessellate(s, IcosphereTessellation{level});
    const std::string what = "icosphere " + std::to_string(level);
    EXPECT_EQ(m.triangleCount(), std::size_t(20) << (2 * level)) << what;
    EXPECT_EQ(m.vertexCount(), std::size_t(10 * (1 << (2 * level)) + 2)) << what;  // Euler: V = F/2 + 2
    EXPECT_TRUE(analyzeTopology(m).closed()) << what;
    expectExactAndOutward(m, sphereSurface(s), s.radius, what);
  }
}

TEST(Tessellation, TorusIsClosedExactAndOutward) {
  const Torus t{{1, 2, 3}, glm::normalize(glm::dvec3(0.3, 1, -0.5)), 1.5, 0.4};
  for (const auto& [major, minor] : {std::pair{3, 3}, {12, 6}, {64, 32}, {200, 100}}) {
    const Mesh m = tessellate(t, TorusTessellation{major, minor});
    const std::string what = "torus " + std::to_string(major) + "x" + std::to_string(minor);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * major * minor)) << what;
    const MeshTopology topo = analyzeTopology(m);
    EXPECT_TRUE(topo.closed()) << what << ": " << topo.boundaryEdges << " boundary, " << topo.misorientedEdges
                               << " misoriented";
    expectExactAndOutward(m, torusSurface(t), t.majorRadius, what);
  }
}

TEST(Tessellation, PlaneGridIsFlatConsistentlyWoundAndOpen) {
  for (const glm::dvec3 normal : {glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0), glm::normalize(glm::dvec3(1, 2, 3))}) {
    const Plane p{{1, -1, 0}, normal, {4, 2}};
    const Mesh m = tessellate(p, PlaneTessellation{5});
    EXPECT_EQ(m.triangleCount(), 50u);
    const MeshTopology topo = analyzeTopology(m);
    EXPECT_EQ(topo.misorientedEdges, 0u);
    EXPECT_EQ(topo.boundaryEdges, 20u);
    EXPECT_FALSE(m.closed);
    const Surface flat{[&](const glm::dvec3&) { return normal; },
                       [&](const glm::dvec3& q) { return std::abs(glm::dot(q - p.center, normal)); }};
    expectExactAndOutward(m, flat, 1, "plane");
    // The rectangle's extent: opposite corners at -size/2 and +size/2 along the tangents.
    EXPECT_NEAR(glm::length(glm::dvec3(m.positions.back() - m.positions.front())), std::hypot(4.0, 2.0), 1e-5);
  }
}

}  // namespace
}  // namespace valo::scene
