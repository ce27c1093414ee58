// The software rasterizer against independent computations: GL's coverage rule evaluated here in
// 64-bit integers, the ray-cast of the same technique (reference/), the thesis' scanline
// formulas, and itself across runs and thread counts.
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/realtime/hybrid_checks.hpp"
#include "tests/realtime/raycast_agreement.hpp"

namespace valo::realtime {
namespace {

namespace fs = std::filesystem;

// A camera at the origin looking down -z with a 90 degree field of view on a square image: the
// point (x, y, -1) lands on pixel coordinates ((x + 1) S / 2, (1 - y) S / 2).
scene::Scene flatCamera(int size) {
  scene::Scene s;
  s.camera.position = {0, 0, 0};
  s.camera.target = {0, 0, -1};
  s.camera.fovYDeg = 90;
  s.camera.width = s.camera.height = size;
  s.camera.near = 0.5;
  s.camera.far = 10;
  s.lights = {scene::DirectionalLight{{0, 0, -1}, {1, 1, 1}}};
  return s;
}

scene::Object meshObject(scene::Mesh mesh) {
  scene::Object o;
  o.name = "mesh";
  scene::MeshShape shape;
  shape.mesh = std::make_shared<const scene::Mesh>(std::move(mesh));
  o.shape = shape;
  o.material.kd = o.material.ka = {0.5, 0.5, 0.5};
  o.tessellation = std::monostate{};
  return o;
}

// GL's rule, written again: the centre (i + 1/2, j + 1/2) is inside when every edge function,
// evaluated exactly in 1/256 px, is positive, or zero on a top or left edge.
bool coveredExact(const std::int64_t (&X)[3], const std::int64_t (&Y)[3], int i, int j) {
  const std::int64_t px = 256 * i + 128, py = 256 * j + 128;
  const std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
  if (area == 0) return false;
  const int order[3] = {0, area > 0 ? 1 : 2, area > 0 ? 2 : 1};  // positive-inside orientation
  for (int k = 0; k < 3; ++k) {
    const int a = order[k], b = order[(k + 1) % 3];
    const std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
    const std::int64_t e = dx * (py - Y[a]) - dy * (px - X[a]);
    const bool topLeft = dy < 0 || (dy == 0 && dx > 0);
    if (e < 0 || (e == 0 && !topLeft)) return false;
  }
  return true;
}

// Draws the triangle (X, Y), in 1/256 px, on an S x S image: the pixels whose coverage differs
// from the rule's, the first `report` of them reported. Adds the rule's covered pixels to `covered`.
int coverageMismatches(const std::int64_t (&X)[3], const std::int64_t (&Y)[3], int S, int n, int& covered, int report) {
  scene::Mesh m;
  for (int k = 0; k < 3; ++k) {
    // Exactly representable: pixel coordinates k / 256 map to x = k / (128 S) - 1.
    const double x = double(X[k]) / (128.0 * S) - 1, y = 1 - double(Y[k]) / (128.0 * S);
    m.positions.emplace_back(float(x), float(y), -1.0f);
    m.normals.emplace_back(0, 0, 1);
  }
  m.triangles = {{0, 1, 2}};
  scene::Scene s = flatCamera(S);
  s.objects = {meshObject(m)};
  s.objects[0].visibility.cull = scene::CullMode::None;  // drawn whichever way it faces
  RasterOptions options;
  options.shading = Shading::Unlit;
  options.countWrites = true;
  const RasterResult r = rasterize(s, options);
  int mismatches = 0;
  for (int j = 0; j < S; ++j)
    for (int i = 0; i < S; ++i) {
      const bool expected = coveredExact(X, Y, i, j);
      covered += expected;
      if (expected != (r.writes[std::size_t(j) * S + i] > 0) && ++mismatches <= report)
        ADD_FAILURE() << "triangle " << n << " (" << X[0] << "," << Y[0] << ") (" << X[1] << "," << Y[1] << ") ("
                      << X[2] << "," << Y[2] << ") pixel " << i << "," << j << ": rule says " << expected;
    }
  return mismatches;
}

TEST(Coverage, RandomTrianglesMatchTheExactRule) {
  constexpr int S = 32;
  std::mt19937 rng(1234);
  std::uniform_int_distribution<std::int64_t> coordinate(0, S * 256);
  std::uniform_int_distribution<int> lattice(0, 3);
  std::uniform_int_distribution<std::int64_t> corner(0, (S - 3) * 256), within(0, 3 * 256);
  int mismatches = 0, covered = 0;
  // 3,000 triangles anywhere in the image, then 3,000 within 3 x 3 pixels: those cover a centre
  // or two, or none, which setup decides itself for the smallest.
  for (int n = 0; n < 6000 && mismatches < 5; ++n) {
    std::int64_t X[3], Y[3];
    const std::int64_t x0 = corner(rng), y0 = corner(rng);
    for (int k = 0; k < 3; ++k) {
      // A quarter of the vertices on pixel-centre lattice lines, so edges pass exactly through centres.
      X[k] = n < 3000 ? coordinate(rng) : x0 + within(rng), Y[k] = n < 3000 ? coordinate(rng) : y0 + within(rng);
      if (lattice(rng) == 0) X[k] = X[k] / 256 * 256 + 128;
      if (lattice(rng) == 0) Y[k] = Y[k] / 256 * 256 + 128;
    }
    mismatches += coverageMismatches(X, Y, S, n, covered, 5 - mismatches);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(covered, 100000);
}

// Triangles with long edges, vertices far outside the image (within the guard band, so not
// clipped) and slivers a few pixels wide but hundreds long: the rasterizer holds the edge
// functions of short edges in 32-bit lanes and of these in 64-bit ones, and both must follow the
// exact rule.
TEST(Coverage, LongEdgesAndFarVerticesMatchTheExactRule) {
  constexpr int S = 512;  // a power of two: the vertices are exact in float (as above)
  std::mt19937 rng(99);
  std::uniform_int_distribution<std::int64_t> far(-3 * S * 256, 4 * S * 256), full(0, S * 256), thin(0, 6 * 256);
  int mismatches = 0, covered = 0;
  for (int n = 0; n < 120 && mismatches < 5; ++n) {
    std::int64_t X[3], Y[3];
    const std::int64_t x0 = full(rng);
    for (int k = 0; k < 3; ++k) {
      if (n < 60) {
        X[k] = far(rng), Y[k] = far(rng);
      } else if (n < 90) {  // a tall sliver
        X[k] = x0 + thin(rng), Y[k] = full(rng);
      } else {  // a wide one
        X[k] = full(rng), Y[k] = x0 + thin(rng);
      }
    }
    mismatches += coverageMismatches(X, Y, S, n, covered, 5 - mismatches);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_GT(covered, 1000000) << "the triangles must cover much of the image";
}

TEST(Coverage, ClosedMeshHasNoCracksAndNoDoubleCoverage) {
  // A convex closed mesh of about 100k triangles: every covered centre belongs to exactly one
  // front triangle (back faces are culled), also at shared edges and vertices.
  scene::Scene s = flatCamera(512);
  s.camera.position = {0.01, 0.02, 3};
  s.camera.target = {0, 0, 0};
  s.camera.fovYDeg = 40;
  scene::Object ball;
  ball.name = "ball";
  ball.shape = scene::Sphere{{0, 0, 0}, 1};
  ball.tessellation = scene::UvSphereTessellation{224, 224};
  s.objects = {ball};
  RasterOptions options;
  options.shading = Shading::Unlit;
  options.countWrites = true;
  const RasterResult r = rasterize(s, options);
  EXPECT_GT(r.stats.triangles, 99000u);
  std::size_t once = 0, twice = 0, holes = 0;
  for (int y = 1; y + 1 < 512; ++y)
    for (int x = 1; x + 1 < 512; ++x) {
      const std::uint32_t w = r.writes[std::size_t(y) * 512 + x];
      once += w == 1;
      twice += w > 1;
      // A hole: uncovered, with covered pixels left and right and above and below.
      holes += w == 0 && r.writes[std::size_t(y) * 512 + x - 1] && r.writes[std::size_t(y) * 512 + x + 1] &&
               r.writes[std::size_t(y - 1) * 512 + x] && r.writes[std::size_t(y + 1) * 512 + x];
    }
  EXPECT_GT(once, 50000u);
  EXPECT_EQ(twice, 0u) << "pixels covered by two front triangles";
  EXPECT_EQ(holes, 0u) << "cracks";
}

class MatchesRayCast : public ::testing::TestWithParam<std::tuple<std::string, Shading>> {};

TEST_P(MatchesRayCast, OnCoveredPixelsAndSilhouettes) {
  const fs::path file = fs::path(VALO_DATA_DIR) / "scenes" / std::get<0>(GetParam());
  const Shading shading = std::get<1>(GetParam());
  const scene::Scene s = scene::loadScene(file, scene::DataPath({VALO_SHARED_MESHES}));
  RasterOptions options;
  options.shading = shading;
  expectMatchesRayCast(s, shading, rasterize(s, options).image, file.filename().string() + " " + shadingName(shading));
}

INSTANTIATE_TEST_SUITE_P(DataScenes, MatchesRayCast,
                         ::testing::Combine(::testing::ValuesIn(kDataScenes),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         sceneAndShadingName);
INSTANTIATE_TEST_SUITE_P(Hybrid, MatchesRayCast,
                         ::testing::Combine(::testing::Values("thesis-hybrid.json"), ::testing::Values(Shading::Scene)),
                         sceneAndShadingName);

class VariantMatchesRayCast : public ::testing::TestWithParam<std::tuple<int, Shading>> {};

TEST_P(VariantMatchesRayCast, OnTheSphereAndTheMeshes) {
  expectVariantMatchesRayCast(rasterize, std::get<0>(GetParam()), std::get<1>(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(ThesisVariants, VariantMatchesRayCast,
                         ::testing::Combine(::testing::Range(0, 3),
                                            ::testing::Values(Shading::Flat, Shading::Gouraud, Shading::Phong)),
                         variantAndShadingName);

TEST(Hybrid, EachObjectIsDrawnWithItsTechnique) {
  test::expectEachObjectDrawnWithItsTechnique(rasterize, "soft", 1.0 / 256, false);
}

TEST(Interpolation, ScreenLinearIsTheThesisScanlineFormula) {
  // One triangle of a plane seen at a grazing angle, Gouraud-shaded under a point light so the
  // vertex colours differ. Screen-linear interpolation is the thesis' scanline rule: along each
  // edge linearly in y, then along the span linearly in x.
  scene::Scene s = flatCamera(128);
  s.camera.position = {0, 0.3, 0};
  s.camera.target = {0, 0, -1};
  s.lights = {scene::PointLight{{0.5, 1, -1.5}, {1, 1, 1}}};
  s.ambient = {0, 0, 0};
  scene::Mesh m;
  m.positions = {{-1, -0.2f, -0.7f}, {1.2f, -0.2f, -0.8f}, {0.1f, -0.2f, -6}};
  m.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  s.objects = {meshObject(m)};
  s.objects[0].material = {{0, 0, 0}, {0.9, 0.9, 0.9}, {0, 0, 0}, 1};

  RasterOptions options;
  options.shading = Shading::Gouraud;
  options.interpolation = Interpolation::Screen;
  const scene::Image screen = rasterize(s, options).image;
  options.interpolation = Interpolation::Perspective;
  const scene::Image perspective = rasterize(s, options).image;

  // The vertex colours (diffuse only) and image positions, computed here.
  const glm::dmat4 clipFromWorld = s.camera.clipFromWorld();
  double vx[3], vy[3], colour[3];
  for (int k = 0; k < 3; ++k) {
    const glm::dvec3 p(m.positions[k]);
    const glm::dvec4 c = clipFromWorld * glm::dvec4(p, 1);
    vx[k] = (c.x / c.w + 1) * 64, vy[k] = (1 - c.y / c.w) * 64;
    const glm::dvec3 L = glm::normalize(glm::dvec3(0.5, 1, -1.5) - p);
    colour[k] = 0.9 * std::max(0.0, L.y);
  }
  const auto scanline = [&](double px, double py) -> std::optional<double> {
    // Where the row meets each edge, and the colour there (linear in y along the edge).
    std::vector<std::pair<double, double>> hits;
    for (int k = 0; k < 3; ++k) {
      const int a = k, b = (k + 1) % 3;
      if ((vy[a] - py) * (vy[b] - py) > 0 || vy[a] == vy[b]) continue;
      const double t = (py - vy[a]) / (vy[b] - vy[a]);
      hits.emplace_back(vx[a] + t * (vx[b] - vx[a]), colour[a] + t * (colour[b] - colour[a]));
    }
    if (hits.size() < 2) return std::nullopt;
    std::sort(hits.begin(), hits.end());
    const auto& [xl, cl] = hits.front();
    const auto& [xr, cr] = hits.back();
    if (px < xl || px > xr) return std::nullopt;
    return cl + (px - xl) / (xr - xl) * (cr - cl);  // along the span, linear in x
  };
  double worst = 0, largestDifference = 0;
  int checked = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      if (screen.at(x, y, 3) == 0) continue;
      const auto expected = scanline(x + 0.5, y + 0.5);
      if (!expected) continue;
      ++checked;
      worst = std::max(worst, std::abs(screen.at(x, y, 0) - *expected));
      largestDifference = std::max(largestDifference, double(std::abs(screen.at(x, y, 0) - perspective.at(x, y, 0))));
    }
  EXPECT_GT(checked, 500);
  EXPECT_LE(worst, 1e-5) << "screen-linear Gouraud against the scanline formula";
  EXPECT_GT(largestDifference, 0.05) << "at a grazing angle perspective-correct interpolation differs";
}

TEST(Clipping, TrianglesCrossingTheNearPlaneAreClippedNotDropped) {
  // A floor running from behind the camera to far ahead: it crosses the near plane.
  scene::Scene s = flatCamera(64);
  scene::Object floor;
  floor.name = "floor";
  floor.shape = scene::Plane{{0, -0.5, -2}, {0, 1, 0}, {4, 8}};
  floor.tessellation = scene::PlaneTessellation{1};
  floor.material.kd = floor.material.ka = {0.5, 0.5, 0.5};
  s.objects = {floor};
  RasterOptions options;
  options.shading = Shading::Phong;
  const RasterResult r = rasterize(s, options);
  EXPECT_GT(r.stats.clipped, 0u);
  const reference::Reference ref(s, {reference::Surface::Phong});
  const reference::Agreement a = reference::measureAgreement(ref, ref.render().image, r.image);
  EXPECT_GT(a.interior, 1000u);
  EXPECT_LE(a.maxError, 2e-4) << "at pixel " << a.maxX << "," << a.maxY;
  EXPECT_EQ(a.unexplainedCoverage, 0u) << "pixel " << a.unexplainedX << "," << a.unexplainedY;
}

}  // namespace
}  // namespace valo::realtime
