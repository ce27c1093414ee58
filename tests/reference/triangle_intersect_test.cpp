// The reference's lane-wise ray/triangle intersection against its scalar one: the shade stage
// refines kLanes hits at a time with intersectTriangleLanes, and the neighbour search of
// refinement uses intersectTriangle, so the two must agree to the bit, or a hit could be
// accepted by one and rejected by the other.
#include <bit>
#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "reference/triangle_intersect.hpp"

namespace {

using namespace valo;
using namespace valo::reference;

void setLane(scene::Vec3L<double>& v, int k, const glm::dvec3& p) { v.x[k] = p.x, v.y[k] = p.y, v.z[k] = p.z; }

TEST(TriangleIntersect, LanesEqualTheScalarIntersectionBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-1.0, 1.0);
  const auto point = [&] { return glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng)); };
  const glm::dvec3 origin(0.1, -0.2, 3.0);
  int hits = 0, misses = 0, degenerate = 0;
  for (int round = 0; round < 2000; ++round) {
    scene::Vec3L<double> d, a, b, c;
    glm::dvec3 ds[scene::kLanes], as[scene::kLanes], bs[scene::kLanes], cs[scene::kLanes];
    for (int k = 0; k < scene::kLanes; ++k) {
      as[k] = point(), bs[k] = point(), cs[k] = point();
      if (k == 7) cs[k] = as[k];                          // degenerate: det = 0 exactly
      if (k == 5) cs[k] = as[k] + 0.5 * (bs[k] - as[k]);  // degenerate up to rounding
      // Aimed at the triangle's centroid, nudged: some rays hit inside, some outside, some on an edge.
      const glm::dvec3 target = (as[k] + bs[k] + cs[k]) / 3.0 + 0.6 * (point() - glm::dvec3(0));
      ds[k] = k == 6 ? as[k] - origin : target - origin;  // lane 6 through a corner
      setLane(d, k, ds[k]), setLane(a, k, as[k]), setLane(b, k, bs[k]), setLane(c, k, cs[k]);
    }
    // Each lane is its own ray here; intersectTriangleLanes shares the origin.
    const TriangleHitLanes lanes = intersectTriangleLanes(origin, d, a, b, c);
    for (int k = 0; k < scene::kLanes; ++k) {
      const TriangleHit h = intersectTriangle(Ray{origin, ds[k]}, as[k], bs[k], cs[k]);
      const std::string at = "round " + std::to_string(round) + ", lane " + std::to_string(k);
      ASSERT_EQ(h.hit, lanes.hit[k] != 0) << at;
      // Bit for bit: == would pass -0 against +0, and NaN never compares equal.
      ASSERT_EQ(std::bit_cast<std::uint64_t>(h.t), std::bit_cast<std::uint64_t>(lanes.t[k])) << at << ": t";
      for (int i = 0; i < 3; ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(h.barycentric[i]),
                  std::bit_cast<std::uint64_t>(scene::component(lanes.barycentric, i)[k]))
            << at << ": barycentric " << i;
      ASSERT_EQ(h.inside(), lanes.inside()[k] != 0) << at;
      ASSERT_EQ(h.strictlyInside(), lanes.strictlyInside()[k] != 0) << at;
      degenerate += !h.hit;
      hits += h.inside();
      misses += h.hit && !h.inside();
    }
  }
  // The rays cover each case the shade stage meets.
  EXPECT_GT(hits, 1000);
  EXPECT_GT(misses, 1000);
  EXPECT_GE(degenerate, 2000);
  RecordProperty("hits", hits), RecordProperty("misses", misses), RecordProperty("degenerate", degenerate);
}

}  // namespace
