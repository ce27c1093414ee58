// The clipper against an independent oracle: points of the original triangle, drawn at random in
// its barycentric coordinates, lie inside the clipped polygon exactly when they satisfy the
// constraints (z >= -w, |x| <= G w, |y| <= G w) evaluated directly. Also: every output vertex
// satisfies them, is the barycentric combination its coordinates say, and the polygon is convex.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "realtime/clipper.hpp"

namespace valo::realtime {
namespace {

struct Triangle {
  glm::dvec4 a, b, c;
};

glm::dvec4 at(const Triangle& t, const glm::dvec3& bary) { return bary.x * t.a + bary.y * t.b + bary.z * t.c; }

// How far inside the constraints a clip-space point is (negative: outside), relative to w's scale.
double margin(const glm::dvec4& p, double guard) {
  return std::min({p.z + p.w, guard * p.w - std::abs(p.x), guard * p.w - std::abs(p.y)});
}

// Whether (u, v) lies inside the convex polygon of the clipped vertices' (bary.y, bary.z), and how
// far from its nearest edge (for skipping samples that rounding may put either side).
std::pair<bool, double> insidePolygon(const ClipPolygon& poly, double u, double v) {
  if (poly.count < 3) return {false, 1};
  double sign = 0, nearest = 1e300;
  bool inside = true;
  for (int i = 0; i < poly.count; ++i) {
    const glm::dvec3& p = poly.v[i].bary;
    const glm::dvec3& q = poly.v[(i + 1) % poly.count].bary;
    const double ex = q.y - p.y, ey = q.z - p.z, length = std::hypot(ex, ey);
    if (length < 1e-15) continue;
    const double cross = (ex * (v - p.z) - ey * (u - p.y)) / length;
    nearest = std::min(nearest, std::abs(cross));
    if (cross != 0) {
      if (sign == 0)
        sign = cross > 0 ? 1 : -1;
      else if ((cross > 0 ? 1 : -1) != sign)
        inside = false;
    }
  }
  return {inside, nearest};
}

TEST(Clipper, ClippedPolygonIsExactlyThePartOfTheTriangleInsideTheConstraints) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-30, 30), z(-8, 8), w(-2, 6), unit(0, 1);
  const double guard = 4;
  int clipped = 0, empty = 0, samples = 0;
  for (int n = 0; n < 3000; ++n) {
    const auto vertex = [&] { return glm::dvec4(xy(rng), xy(rng), z(rng), w(rng)); };
    const Triangle t{vertex(), vertex(), vertex()};
    const ClipPolygon poly = clipTriangle(t.a, t.b, t.c, guard);
    ASSERT_LE(poly.count, ClipPolygon::kMax);
    (poly.count == 0 ? empty : clipped)++;
    for (int i = 0; i < poly.count; ++i) {
      const ClipVertex& cv = poly.v[i];
      EXPECT_NEAR(cv.bary.x + cv.bary.y + cv.bary.z, 1.0, 1e-12) << "triangle " << n;
      const glm::dvec4 expected = at(t, cv.bary);
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(cv.clip[k], expected[k], 1e-9 * (1 + std::abs(expected[k]))) << "triangle " << n;
      EXPECT_GE(margin(cv.clip, guard), -1e-9 * (1 + std::abs(cv.clip.w)))
          << "triangle " << n << " vertex " << i << " outside";
    }
    for (int s = 0; s < 200; ++s) {
      double u = unit(rng), v = unit(rng);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      const glm::dvec3 bary(1 - u - v, u, v);
      const double m = margin(at(t, bary), guard);
      const auto [in, edge] = insidePolygon(poly, u, v);
      if (std::abs(m) < 1e-6 || edge < 1e-9) continue;  // on a constraint or an edge: either side
      ++samples;
      ASSERT_EQ(in, m > 0) << "triangle " << n << ", sample (" << u << ", " << v << "): margin " << m << ", "
                           << poly.count << "-gon";
    }
  }
  // The random triangles exercise every outcome.
  EXPECT_GT(clipped, 300);
  EXPECT_GT(empty, 300);
  EXPECT_GT(samples, 300000);
}

}  // namespace
}  // namespace valo::realtime
