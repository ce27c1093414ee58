// The closed-form intersections on rays chosen to break naive formulas: far from the shape,
// grazing it, and from inside it.
#include <cmath>
#include <optional>
#include <type_traits>
#include <variant>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "reference/analytic_intersect.hpp"

namespace valo::reference {
namespace {

TEST(AnalyticIntersect, SphereFarAwayKeepsFullPrecision) {
  // A unit sphere seen from 1e6 away: b^2 - c cancels catastrophically in the textbook formula.
  const scene::Sphere s{{0, 0, 0}, 1};
  const Ray ray{{0.5, 0.25, 1e6}, {0, 0, -1}};
  const auto t = intersect(s, ray, 0, 1e9);
  ASSERT_TRUE(t);
  const double exact = 1e6 - std::sqrt(1.0 - 0.25 - 0.0625);
  EXPECT_NEAR(*t, exact, 1e-9);
  const glm::dvec3 p = ray.origin + *t * ray.direction;
  EXPECT_NEAR(glm::length(p), 1.0, 1e-9);
}

TEST(AnalyticIntersect, SphereFromInsideHitsTheFarSide) {
  const auto t = intersect(scene::Sphere{{0, 0, 0}, 2}, Ray{{0, 0, 0}, {0, 0, 1}}, 1e-9, 100);
  ASSERT_TRUE(t);
  EXPECT_DOUBLE_EQ(*t, 2.0);
  EXPECT_FALSE(intersect(scene::Sphere{{0, 0, 0}, 2}, Ray{{0, 0, 5}, {0, 0, 1}}, 0, 100));
}

TEST(AnalyticIntersect, PlaneIsAFiniteRectangle) {
  const scene::Plane p{{0, 0, 0}, {0, 1, 0}, {2, 4}};  // u = x, w = z
  EXPECT_TRUE(intersect(p, Ray{{0.9, 1, 1.9}, {0, -1, 0}}, 0, 10));
  EXPECT_FALSE(intersect(p, Ray{{1.1, 1, 0}, {0, -1, 0}}, 0, 10));
  EXPECT_FALSE(intersect(p, Ray{{0, 1, 2.1}, {0, -1, 0}}, 0, 10));
  EXPECT_FALSE(intersect(p, Ray{{0, 1, 0}, {1, 0, 0}}, 0, 10)) << "parallel";
}

TEST(AnalyticIntersect, TorusRootsLieOnTheSurfaceIncludingGrazingRays) {
  const scene::Torus t{{0, 0, 0}, {0, 1, 0}, 1.0, 0.25};
  const auto distance = [&](const glm::dvec3& p) {
    return std::abs(std::hypot(std::hypot(p.x, p.z) - 1.0, p.y) - 0.25);
  };
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    // Rays along x at heights that sweep up to the tube's top, the last ones grazing it to 1e-8
    // of its radius: at z <= 1 each passes over the core circle, so every one of them hits.
    const double y = 0.25 * (1 - std::pow(10.0, -8.0 * i / 2000));
    const Ray ray{{-3, y, 1.0 - 0.01 * (i % 7)}, {1, 0, 0}};
    const auto hit = intersect(t, ray, 0, 10);
    if (!hit) continue;
    ++hits;
    const glm::dvec3 p = ray.origin + *hit * ray.direction;
    ASSERT_LT(distance(p), 1e-12) << "ray " << i << " at height " << y;
    // The first hit: nothing of the torus between the origin and it.
    for (double s = 0; s < *hit - 1e-6; s += 1e-3) {
      const glm::dvec3 q = ray.origin + s * ray.direction;
      ASSERT_GT(std::hypot(std::hypot(q.x, q.z) - 1.0, q.y), 0.25 - 1e-12) << "ray " << i << " skipped a nearer root";
    }
  }
  EXPECT_EQ(hits, 2000);
  // Through the hole along the axis: no hit; from the centre outwards: the inner wall.
  EXPECT_FALSE(intersect(t, Ray{{0, 5, 0}, {0, -1, 0}}, 0, 100));
  const auto inner = intersect(t, Ray{{0, 0, 0}, {1, 0, 0}}, 0, 100);
  ASSERT_TRUE(inner);
  EXPECT_NEAR(*inner, 0.75, 1e-14);
}

TEST(AnalyticIntersect, TorusBoundsAreExactForATiltedAxis) {
  const scene::Torus t{{1, 2, 3}, glm::normalize(glm::dvec3(0, 1, 1)), 1.0, 0.25};
  const scene::Bounds b = boundsOf(t);
  // Axis in the y-z plane: the ring spans x fully (R) and y, z by R sqrt(1/2).
  EXPECT_NEAR(b.max.x - 1, 1.25, 1e-15);
  EXPECT_NEAR(b.max.y - 2, std::sqrt(0.5) + 0.25, 1e-15);
  EXPECT_NEAR(3 - b.min.z, std::sqrt(0.5) + 0.25, 1e-15);
}

TEST(AnalyticIntersect, PlacedShapeLanesAgreeWithTheScalarIntersection) {
  // PlacedShape::intersect runs kLanes rays at once, by halves where the build splits a vector
  // of kLanes doubles (AVX2): lane k must be the scalar intersect() of ray k in object space, and
  // each hit must lie on the shape.
  const glm::dmat4 worldFromObject = glm::translate(glm::dmat4(1), glm::dvec3(0.3, -0.2, 0.1)) *
                                     glm::rotate(glm::dmat4(1), 0.7, glm::normalize(glm::dvec3(1, 2, 3))) *
                                     glm::scale(glm::dmat4(1), glm::dvec3(1.5, 0.8, 1.2));
  const glm::dmat4 objectFromWorld = glm::inverse(worldFromObject);
  const scene::Shape shapes[] = {scene::Sphere{{0.1, 0, 0}, 1}, scene::Plane{{0, 0, 0}, {0, 0, 1}, {2, 3}},
                                 scene::Torus{{0, 0, 0}, {0, 0, 1}, 1.0, 0.3}};
  const auto onSurface = [](const scene::Shape& shape, const glm::dvec3& p) {
    return std::visit(
        [&](const auto& s) -> double {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, scene::Sphere>) return glm::length(p - s.center) - s.radius;
          if constexpr (std::is_same_v<S, scene::Plane>) return glm::dot(p - s.center, s.normal);
          if constexpr (std::is_same_v<S, scene::Torus>)
            return std::hypot(std::hypot(p.x, p.y) - s.majorRadius, p.z) - s.minorRadius;
          return 0.0;
        },
        shape);
  };
  const glm::dvec3 origin(0.2, 0.1, 5);
  int hits = 0;
  for (const scene::Shape& shape : shapes)
    for (CullMode cull : {CullMode::None, CullMode::Back, CullMode::Front}) {
      const PlacedShape placed(shape, objectFromWorld, cull);
      const glm::dvec3 localOrigin = placed.localPoint(origin);
      for (int fan = 0; fan < 16; ++fan) {
        scene::Vec3L<double> d;
        scene::Lanes<double> tMax;
        for (int k = 0; k < scene::kLanes; ++k) {
          // A fan of rays across the shape, some missing it; every third lane's tMax cuts it off.
          const double u = (k - 3.5) / 3.0, v = (fan - 7.5) / 6.0;
          d.x[k] = u - 0.2, d.y[k] = v - 0.1, d.z[k] = -5 - 0.1 * k;
          tMax[k] = k % 3 == 2 ? 4.2 : 100.0;
        }
        const LaneHits<> lanes = placed.intersect(localOrigin, d, 1e-9, tMax);
        for (int k = 0; k < scene::kLanes; ++k) {
          const glm::dvec3 dk(d.x[k], d.y[k], d.z[k]);
          const Ray local{localOrigin, glm::dmat3(objectFromWorld) * dk};
          const auto t = std::visit(
              [&](const auto& s) -> std::optional<double> {
                if constexpr (std::is_same_v<std::decay_t<decltype(s)>, scene::MeshShape>)
                  return std::nullopt;
                else
                  return intersect(s, local, 1e-9, tMax[k], cull);
              },
              shape);
          ASSERT_EQ(bool(lanes.hit[k]), t.has_value())
              << "shape " << shape.index() << ", fan " << fan << ", lane " << k;
          if (!t) continue;
          ++hits;
          EXPECT_EQ(lanes.t[k], *t) << "shape " << shape.index() << ", fan " << fan << ", lane " << k;
          const glm::dvec3 p = placed.localPoint(origin + lanes.t[k] * dk);
          EXPECT_NEAR(onSurface(shape, p), 0.0, 1e-12) << "shape " << shape.index() << ", lane " << k;
        }
      }
    }
  EXPECT_GT(hits, 300) << "the fans must hit every shape";
}

}  // namespace
}  // namespace valo::reference
