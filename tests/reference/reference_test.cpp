// The reference against an independent closed-form evaluation in long double written here (ray,
// intersection and lighting equations all re-derived), at random pixels of a 1080p image and at
// pixels on the silhouette; then refinement, determinism and the specialized kernels.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "reference/reference.hpp"
#include "scene/isa.hpp"
#include "tests/hybrid_scene.hpp"
#include "tests/reference/brute_force_caster.hpp"

namespace valo::reference {
namespace {

using oracle::LD;
using oracle::V;

scene::Scene testScene(scene::Shape shape, scene::LightingModel model, double shininess) {
  scene::Scene s;
  s.camera.position = {0.4, 0.3, 6};
  s.camera.target = {0, 0, 0};
  s.camera.up = {0, 1, 0};
  s.camera.fovYDeg = 30;
  s.camera.width = 1920;
  s.camera.height = 1080;
  s.lightingModel = model;
  s.ambient = {0.05, 0.06, 0.07};
  s.lights = {scene::DirectionalLight{glm::normalize(glm::dvec3(-1, -1, -2)), {0.9, 0.8, 0.7}},
              scene::PointLight{{2, 3, 4}, {5, 5, 5}, {1, 0.1, 0.05}}};
  scene::Object o;
  o.name = "shape";
  o.shape = std::move(shape);
  o.material = {{0.1, 0.15, 0.2}, {0.6, 0.4, 0.3}, {0.5, 0.5, 0.45}, shininess};
  o.tessellation = scene::defaultTessellation(o.shape);
  s.objects = {o};
  return s;
}

bool isCovered(const scene::Image& image, int x, int y) { return image.at(x, y, 3) > 0; }

std::size_t coveredPixels(const scene::Image& image) {
  std::size_t n = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) n += isCovered(image, x, y);
  return n;
}

// The primary ray and the lighting equations re-derived in long double (brute_force_caster.hpp).
using oracle::lighting;
using oracle::rayDirection;

struct Exact {
  V position, normal, colour;
};

// Closed forms for the three analytic shapes, in world space (the test scenes use no transform
// unless a case says so).
std::optional<Exact> exactSphere(const scene::Scene& s, const V& d, const V& centre, LD radius) {
  const V eye(s.camera.position);
  const V f = eye - centre;
  const LD b = glm::dot(f, d);
  const V closest = f - b * d;
  const LD disc = radius * radius - glm::dot(closest, closest);
  if (disc < 0) return std::nullopt;
  const LD c = glm::dot(f, f) - radius * radius;
  const LD q = -(b + std::copysign(std::sqrt(disc), b));
  LD t = std::min(q, c / q);
  if (t <= 0) t = std::max(q, c / q);
  const V P = eye + t * d, N = (P - centre) / radius;
  return Exact{P, N, lighting(s, s.objects[0].material, P, N, eye)};
}

std::optional<Exact> exactPlane(const scene::Scene& s, const V& d, const scene::Plane& p) {
  const V eye(s.camera.position), n(p.normal), c(p.center);
  const LD t = glm::dot(c - eye, n) / glm::dot(d, n);
  if (!(t > 0)) return std::nullopt;
  const V P = eye + t * d;
  const scene::AxisFrame f = scene::axisFrame(p.normal);
  if (std::abs(glm::dot(P - c, V(f.u))) > LD(p.size.x) / 2 || std::abs(glm::dot(P - c, V(f.w))) > LD(p.size.y) / 2)
    return std::nullopt;
  return Exact{P, n, lighting(s, s.objects[0].material, P, n, eye)};
}

// The torus (axis +y through the origin) by dense sampling of its implicit function along the
// ray, then bisection, all in long double.
std::optional<Exact> exactTorus(const scene::Scene& s, const V& d, LD R, LD r) {
  const V eye(s.camera.position);
  const auto g = [&](LD t) {
    const V p = eye + t * d;
    const LD rho = std::sqrt(p.x * p.x + p.z * p.z);
    return (rho - R) * (rho - R) + p.y * p.y - r * r;
  };
  const LD t0 = glm::length(eye) - (R + r) - 1e-3L, t1 = glm::length(eye) + (R + r);
  const int steps = 40000;
  LD a = t0, ga = g(a);
  for (int i = 1; i <= steps; ++i) {
    LD b = t0 + (t1 - t0) * i / steps;
    const LD gb = g(b);
    if ((ga < 0) != (gb < 0)) {
      for (int k = 0; k < 200; ++k) {
        const LD m = (a + b) / 2, gm = g(m);
        if ((gm < 0) == (ga < 0))
          a = m, ga = gm;
        else
          b = m;
      }
      const V P = eye + a * d;
      const V ring = R * glm::normalize(V(P.x, 0, P.z));
      const V N = glm::normalize(P - ring);
      return Exact{P, N, lighting(s, s.objects[0].material, P, N, eye)};
    }
    a = b, ga = gb;
  }
  return std::nullopt;
}

// 150 random covered pixels and 50 on the silhouette (covered, with an uncovered 4-neighbour or
// the other way round), compared with the closed form.
void checkAgainstClosedForm(const scene::Scene& s, const std::function<std::optional<Exact>(const V&)>& exact,
                            const std::string& what) {
  const Reference ref(s, {});
  const ReferenceResult frame = ref.render();
  const scene::Image& img = frame.image;
  std::vector<std::pair<int, int>> covered, silhouette;
  for (int y = 1; y + 1 < img.height(); ++y)
    for (int x = 1; x + 1 < img.width(); ++x) {
      const float a = img.at(x, y, 3);
      if (a > 0) covered.emplace_back(x, y);
      if (a != img.at(x - 1, y, 3) || a != img.at(x + 1, y, 3) || a != img.at(x, y - 1, 3) || a != img.at(x, y + 1, 3))
        silhouette.emplace_back(x, y);
    }
  ASSERT_GT(covered.size(), 1000u) << what;
  ASSERT_GT(silhouette.size(), 100u) << what;
  std::mt19937 rng(42);
  std::vector<std::pair<int, int>> pixels;
  for (int i = 0; i < 150; ++i) pixels.push_back(covered[rng() % covered.size()]);
  for (int i = 0; i < 50; ++i) pixels.push_back(silhouette[rng() % silhouette.size()]);

  const LD scale = 1;  // the shapes are about unit size
  int failures = 0;
  for (const auto& [x, y] : pixels) {
    if (failures > 5) break;
    const std::optional<Exact> e = exact(rayDirection(s.camera, x + 0.5L, y + 0.5L));
    const std::optional<Sample> r = ref.probe(x + 0.5, y + 0.5);
    const std::string at = what + " pixel " + std::to_string(x) + "," + std::to_string(y);
    if (e.has_value() != r.has_value()) {
      ++failures;
      ADD_FAILURE() << at << ": closed form " << (e ? "hits" : "misses") << ", reference " << (r ? "hits" : "misses");
      continue;
    }
    EXPECT_EQ(img.at(x, y, 3), r ? 1.0f : 0.0f) << at << ": render() and probe() disagree on coverage";
    if (!e) continue;
    const LD dp = glm::length(V(r->position) - e->position), dn = glm::length(V(r->normal) - e->normal);
    LD dc = 0;
    for (int c = 0; c < 3; ++c) dc = std::max(dc, std::abs(LD(r->terms.total()[c]) - e->colour[c]));
    if (dp > 1e-12L * scale || dn > 1e-12L || dc > 1e-11L) ++failures;
    EXPECT_LE(dp, 1e-12L * scale) << at << ": position";
    EXPECT_LE(dn, 1e-12L) << at << ": normal";
    EXPECT_LE(dc, 1e-11L) << at << ": intensity";
    EXPECT_EQ(img.at(x, y, 0), float(r->terms.total().x)) << at << ": render() and probe() disagree";
  }
}

class ClosedForm : public ::testing::TestWithParam<std::tuple<scene::LightingModel, double>> {};

TEST_P(ClosedForm, Sphere) {
  const auto [model, n] = GetParam();
  const scene::Scene s = testScene(scene::Sphere{{0.1, -0.2, 0.3}, 1.2}, model, n);
  checkAgainstClosedForm(
      s, [&](const V& d) { return exactSphere(s, d, V(0.1L, -0.2L, 0.3L), 1.2L); }, "sphere");
}

TEST_P(ClosedForm, TransformedSphereIsTheSphereItMapsTo) {
  const auto [model, n] = GetParam();
  scene::Scene s = testScene(scene::Sphere{{0.1, 0, 0}, 0.8}, model, n);
  s.objects[0].transform = {{0.2, -0.1, 0.3}, {10, 20, 30}, glm::dvec3(1.5)};
  const glm::dvec3 centre(s.objects[0].transform.worldFromObject() * glm::dvec4(0.1, 0, 0, 1));
  checkAgainstClosedForm(
      s, [&](const V& d) { return exactSphere(s, d, V(centre), 1.2L); }, "transformed sphere");
}

TEST_P(ClosedForm, Plane) {
  const auto [model, n] = GetParam();
  const scene::Plane p{{0, -0.5, 0}, glm::normalize(glm::dvec3(0.1, 1, 0.4)), {3, 2}};
  const scene::Scene s = testScene(p, model, n);
  checkAgainstClosedForm(
      s, [&](const V& d) { return exactPlane(s, d, p); }, "plane");
}

TEST_P(ClosedForm, Torus) {
  const auto [model, n] = GetParam();
  scene::Scene s = testScene(scene::Torus{{0, 0, 0}, {0, 1, 0}, 1.2, 0.4}, model, n);
  s.camera.position = {0.5, 3, 5};  // looking down through the hole
  checkAgainstClosedForm(
      s, [&](const V& d) { return exactTorus(s, d, 1.2L, 0.4L); }, "torus");
}

INSTANTIATE_TEST_SUITE_P(ModelsAndExponents, ClosedForm,
                         ::testing::Combine(::testing::Values(scene::LightingModel::Phong,
                                                              scene::LightingModel::BlinnPhong),
                                            ::testing::Values(10.0, 100.0, 10000.0)),
                         [](const auto& param) {
                           return std::string(std::get<0>(param.param) == scene::LightingModel::Phong ? "Phong"
                                                                                                      : "BlinnPhong") +
                                  "_n" + std::to_string(int(std::get<1>(param.param)));
                         });

scene::Scene millionTriangleSphere() {
  scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 1.5}, scene::LightingModel::BlinnPhong, 50);
  s.lights.resize(1);
  s.objects[0].tessellation = scene::UvSphereTessellation{1000, 500};  // 998,000 triangles
  return s;
}

TEST(Refinement, MillionTriangleSphereHasNoLeaksAndNeedsRefinement) {
  const scene::Scene s = millionTriangleSphere();
  ReferenceOptions options;
  options.surface = Surface::Phong;
  const Reference refined(s, options);
  const ReferenceStats on = refined.render().stats;
  EXPECT_EQ(on.leaks, 0u);
  EXPECT_EQ(on.outsideHits, 0u) << "refined hits all lie inside their triangle";
  EXPECT_EQ(on.unresolvedHits, 0u);
  EXPECT_GT(on.refinedHits, 0u) << "Embree's float hit picked a wrong neighbour somewhere";

  // The same with the hit triangle taken from Embree's float result as it is: shading then uses
  // barycentrics outside the triangle for exactly the hits refinement moves.
  options.refine = false;
  const ReferenceStats off = Reference(s, options).render().stats;
  EXPECT_EQ(off.outsideHits, on.refinedHits);
  EXPECT_GT(off.outsideHits, 0u);
}

void expectBitIdentical(const scene::Image& a, const scene::Image& b, const std::string& what) {
  ASSERT_EQ(a.pixels().size(), b.pixels().size()) << what;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.pixels().size(); ++i)
    differ += std::memcmp(&a.pixels()[i], &b.pixels()[i], sizeof(float)) != 0;
  EXPECT_EQ(differ, 0u) << what << ": values that differ";
}

TEST(Determinism, BitIdenticalBetweenRunsAndThreadCounts) {
  scene::Scene s = testScene(scene::Torus{{0, 0, 0}, {0.3, 1, 0.2}, 1.2, 0.4}, scene::LightingModel::Phong, 30);
  s.camera.width = 480, s.camera.height = 270;
  for (Surface surface : {Surface::Exact, Surface::Flat, Surface::Gouraud, Surface::Phong}) {
    ReferenceOptions options;
    options.surface = surface;
    options.aov = true;
    options.threads = 1;
    const scene::Image one = renderReference(s, options).image;
    options.threads = 2;
    const scene::Image two = renderReference(s, options).image;
    const scene::Image again = renderReference(s, options).image;
    expectBitIdentical(one, two, std::string(surfaceName(surface)) + ", 1 vs 2 threads");
    expectBitIdentical(two, again, std::string(surfaceName(surface)) + ", run to run");
  }
}

TEST(Specialization, EveryKernelMatchesTheGeneralOne) {
  // Scenes that select each specialization: no specular, no ambient, one directional light,
  // several directional lights, point lights.
  std::vector<scene::Scene> scenes;
  for (int variant = 0; variant < 5; ++variant) {
    scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 1.2},
                               variant % 2 ? scene::LightingModel::Phong : scene::LightingModel::BlinnPhong, 40);
    s.camera.width = 320, s.camera.height = 180;
    if (variant == 0) s.objects[0].material.ks = glm::dvec3(0);
    if (variant == 1) s.ambient = glm::dvec3(0);
    if (variant == 2) s.lights.resize(1);
    if (variant == 3) s.lights = {s.lights[0], scene::DirectionalLight{{1, -0.5, -1}, {0.3, 0.3, 0.3}}};
    scenes.push_back(s);
  }
  for (std::size_t i = 0; i < scenes.size(); ++i)
    for (Surface surface : {Surface::Exact, Surface::Gouraud}) {
      ReferenceOptions options;
      options.surface = surface;
      const Reference special(scenes[i], options);
      options.specialize = false;
      const Reference general(scenes[i], options);
      double worst = 0;
      for (int y = 0; y < 180; y += 3)
        for (int x = 0; x < 320; x += 3) {
          const auto a = special.probe(x + 0.5, y + 0.5), b = general.probe(x + 0.5, y + 0.5);
          ASSERT_EQ(a.has_value(), b.has_value());
          if (a) worst = std::max(worst, glm::length(a->terms.total() - b->terms.total()));
        }
      EXPECT_LE(worst, 1e-15) << "scene variant " << i << ", " << surfaceName(surface);
    }
}

// --surface scene: each object ray-cast as its own "shading", bit for bit what the surface of
// that technique gives it, with every channel (the lighting terms, N, Z, id).
TEST(SceneSurface, EachObjectIsRayCastAsItsTechnique) {
  const scene::Scene s = test::hybridScene();
  ReferenceOptions options;
  options.aov = true;
  options.surface = Surface::Scene;
  const scene::Image mixed = renderReference(s, options).image;
  const int id = mixed.channel("id");
  std::size_t checked[3] = {};
  for (const Surface surface : {Surface::Flat, Surface::Gouraud, Surface::Phong}) {
    options.surface = surface;
    const scene::Image single = renderReference(s, options).image;
    std::size_t differ = 0;
    for (int y = 0; y < mixed.height(); ++y)
      for (int x = 0; x < mixed.width(); ++x) {
        const float object = mixed.at(x, y, id);
        if (object < 0 || objectSurface(s.objects[std::size_t(object)].shading) != surface) continue;
        ++checked[int(surface) - 1];
        for (int c = 0; c < mixed.channelCount(); ++c)
          if (mixed.at(x, y, c) != single.at(x, y, c) && ++differ <= 3)
            ADD_FAILURE() << "pixel " << x << "," << y << " channel " << mixed.channels()[std::size_t(c)] << ": "
                          << mixed.at(x, y, c) << " under scene, " << single.at(x, y, c) << " under "
                          << surfaceName(surface);
      }
    EXPECT_EQ(differ, 0u) << surfaceName(surface);
  }
  for (const std::size_t n : checked) EXPECT_GT(n, 5000u) << "pixels of each technique's object";
}

TEST(ScreenBounds, PixelsOutsideTheGeometryAreNotCast) {
  scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 0.3}, scene::LightingModel::Phong, 10);
  const ReferenceResult r = renderReference(s, {});
  EXPECT_LT(r.stats.rays, std::size_t(1920) * 1080 / 10);
  // Every pixel whose centre ray meets the sphere is covered: the culling loses nothing. The
  // oracle is the ray-sphere discriminant in long double at every pixel centre (not the frame's
  // own hit count, which counts the same lanes as its coverage); rays within 1e-9 of tangency
  // may go either way.
  const oracle::V eye(s.camera.position);
  std::size_t inside = 0, tangent = 0;
  for (int y = 0; y < s.camera.height; ++y)
    for (int x = 0; x < s.camera.width; ++x) {
      const oracle::V d = rayDirection(s.camera, x + 0.5L, y + 0.5L);
      const oracle::LD b = glm::dot(eye, d), disc = b * b - (glm::dot(eye, eye) - 0.3L * 0.3L);
      if (std::fabs(disc) <= 1e-9L * b * b)
        ++tangent;
      else
        inside += disc > 0;
    }
  const std::size_t covered = coveredPixels(r.image);
  EXPECT_GT(inside, 10000u);
  EXPECT_GE(covered, inside) << tangent << " pixel centres are within 1e-9 of tangency";
  EXPECT_LE(covered, inside + tangent);
}

// The rays cast are bounded by the projected box of an analytic shape and by the projected
// vertices of a mesh; every pixel outside is background. probe() casts its ray regardless of
// those bounds: it must find nothing wherever render() left background, and something wherever
// render() covered the pixel.
TEST(ScreenBounds, CullingLosesNoPixel) {
  scene::Scene s = testScene(scene::Sphere{{0.1, -0.05, 0}, 0.3}, scene::LightingModel::Phong, 10);
  for (const Surface surface : {Surface::Exact, Surface::Phong}) {
    ReferenceOptions options;
    options.surface = surface;
    options.width = 480, options.height = 270;
    const Reference ref(s, options);
    const ReferenceResult r = ref.render();
    std::size_t mismatched = 0;
    for (int y = 0; y < r.image.height(); ++y)
      for (int x = 0; x < r.image.width(); ++x)
        mismatched += ref.probe(x + 0.5, y + 0.5).has_value() != isCovered(r.image, x, y);
    EXPECT_GT(coveredPixels(r.image), 1000u) << surfaceName(surface);
    EXPECT_LT(r.stats.rays, std::size_t(480) * 270 / 4) << surfaceName(surface);
    EXPECT_EQ(mismatched, 0u) << surfaceName(surface) << ": pixels where render() and probe() disagree on coverage";
  }
}

// A sphere's rays are bounded by its outline's own range, not its box's (reference.cpp,
// sphereClipRange), also where a transform makes it an ellipsoid: probe() finds nothing outside
// what render() covered, and the rays cast are the covered pixels' bounding box with a few
// pixels of margin (the box's corners would cast about 1.6 times as many for these).
TEST(ScreenBounds, EllipsoidsAreCastWithinTheirOutline) {
  struct Case {
    glm::dvec3 centre, scale, rotateDeg;
  };
  const Case cases[] = {{{0, 0, 0}, {1.5, 1, 1}, {0, 0, 30}},
                        {{0.6, -0.3, 1.5}, {0.5, 1.2, 0.7}, {20, 40, 10}},
                        {{-1.1, 0.5, -0.5}, {1, 1, 1}, {0, 0, 0}},    // partly outside the frame
                        {{0.2, 0.1, 3.6}, {1, 0.4, 1}, {60, 0, 0}}};  // near the eye
  for (const Case& c : cases) {
    scene::Scene s = testScene(scene::Sphere{{0.05, 0, 0}, 0.4}, scene::LightingModel::Phong, 10);
    s.objects[0].transform = {c.centre, c.rotateDeg, c.scale};
    ReferenceOptions options;
    options.width = 480, options.height = 270;
    const Reference ref(s, options);
    const ReferenceResult r = ref.render();
    std::size_t mismatched = 0;
    int x0 = options.width, y0 = options.height, x1 = -1, y1 = -1;
    for (int y = 0; y < options.height; ++y)
      for (int x = 0; x < options.width; ++x) {
        const bool found = ref.probe(x + 0.5, y + 0.5).has_value();
        mismatched += found != isCovered(r.image, x, y);
        if (found) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    const std::string at = fmt::format("sphere at ({}, {}, {})", c.centre.x, c.centre.y, c.centre.z);
    ASSERT_GT(coveredPixels(r.image), 500u) << at;
    EXPECT_EQ(mismatched, 0u) << at << ": pixels where render() and probe() disagree on coverage";
    const std::size_t tight = std::size_t(x1 - x0 + 1 + 6) * std::size_t(y1 - y0 + 1 + 6);
    EXPECT_LE(r.stats.rays, tight) << at << ": covered x " << x0 << ".." << x1 << ", y " << y0 << ".." << y1;
  }
}

// A scene of a few spheres and planes is traced without Embree (embree_scene.cpp,
// traceShapes); probe() traces each pixel's ray through Embree's user geometry instead. Both
// must find the same nearest object, at the same depth, lit the same, where two spheres (one
// stretched and turned) cut into each other above a plane.
TEST(HitStage, AFewShapesTracedDirectlyMatchEmbree) {
  scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 0.5}, scene::LightingModel::BlinnPhong, 30);
  scene::Object second = s.objects[0];
  second.name = "stretched";
  second.shape = scene::Sphere{{0, 0, 0}, 0.35};
  second.transform = {{0.4, 0.1, 0.3}, {0, 0, 20}, {1, 1.5, 1}};
  scene::Object floor = s.objects[0];
  floor.name = "floor";
  floor.shape = scene::Plane{{0, -0.5, 0}, {0, 1, 0}, {3, 3}};
  s.objects = {s.objects[0], second, floor};
  ReferenceOptions options;
  options.width = 320, options.height = 180;
  options.aov = true;
  const Reference ref(s, options);
  const ReferenceResult r = ref.render();
  ASSERT_NE(std::find_if(r.stats.explain.begin(), r.stats.explain.end(),
                         [](const std::string& line) { return line.find("directly") != std::string::npos; }),
            r.stats.explain.end())
      << "the scene is not traced directly";
  const int id = r.image.channel("id"), z = r.image.channel("Z");
  std::size_t differ = 0, objects[3] = {};
  for (int y = 0; y < options.height; ++y)
    for (int x = 0; x < options.width; ++x) {
      const std::optional<Sample> embree = ref.probe(x + 0.5, y + 0.5);
      const float object = r.image.at(x, y, id);
      if (!embree) {
        differ += object != -1;
        continue;
      }
      ++objects[std::min<std::size_t>(embree->object, 2)];
      const glm::dvec3 colour = embree->terms.ambient + embree->terms.diffuse + embree->terms.specular;
      const bool same = object == float(embree->object) && r.image.at(x, y, z) == float(embree->t) &&
                        r.image.at(x, y, 0) == float(colour.x) && r.image.at(x, y, 1) == float(colour.y) &&
                        r.image.at(x, y, 2) == float(colour.z);
      if (!same && ++differ <= 3)
        ADD_FAILURE() << "pixel " << x << "," << y << ": object " << object << " at depth " << r.image.at(x, y, z)
                      << " in the frame, " << embree->object << " at " << embree->t << " through Embree";
    }
  EXPECT_EQ(differ, 0u);
  for (const std::size_t n : objects) EXPECT_GT(n, 500u) << "pixels of each object";
}

// The hit stage alone, which bench/ times for its throughput, casts the frame's rays: it hits
// every pixel render() covers, and no other, for analytic and mesh hits alike.
TEST(HitStage, HitsWhatTheFrameCovers) {
  const scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 0.3}, scene::LightingModel::Phong, 10);
  for (const Surface surface : {Surface::Exact, Surface::Phong}) {
    ReferenceOptions options;
    options.surface = surface;
    const Reference ref(s, options);
    const ReferenceResult r = ref.render();
    const std::size_t n = coveredPixels(r.image);
    EXPECT_GT(n, 0u);
    EXPECT_EQ(ref.trace(), n) << surfaceName(surface);
  }
}

// Embree picks its kernels at run time; the reference caps them at the level its own tiles run at
// (scene/isa.hpp), so that a run capped by VALO_MAX_ISA, or a native build for an AVX2 machine on
// a wider one, traces as a machine of that level would. Embree's own account of its device (the
// packets it traverses natively) must give the level's register width in floats.
TEST(HitStage, EmbreeRunsAtTheRenderersLevel) {
  struct Reset {
    ~Reset() { scene::setMaxIsa(std::nullopt); }
  } reset;
  const auto floatsPerRegister = [](scene::Isa isa) {
    switch (isa) {
      case scene::Isa::X86_64_V2:
        return 4;
      case scene::Isa::X86_64_V3:
        return 8;
      case scene::Isa::X86_64_V4:
        return 16;
      case scene::Isa::Native:
        break;
    }
#if defined(__AVX512F__)
    return 16;
#elif defined(__AVX__)
    return 8;
#else
    return 4;
#endif
  };
  const scene::Scene s = testScene(scene::Sphere{{0, 0, 0}, 0.3}, scene::LightingModel::Phong, 10);
  for (const scene::Isa isa : scene::runnableIsas()) {
    scene::setMaxIsa(isa);
    ReferenceOptions options;
    options.surface = Surface::Phong;  // the tessellated sphere, through Embree
    options.width = 64, options.height = 48;
    const ReferenceResult r = Reference(s, options).render();
    const auto rays = std::find_if(r.stats.explain.begin(), r.stats.explain.end(),
                                   [](const std::string& line) { return line.starts_with("rays:"); });
    ASSERT_NE(rays, r.stats.explain.end()) << "no rays line in explain";
    const std::string expected = fmt::format("Embree's native packets {} rays wide", floatsPerRegister(isa));
    EXPECT_NE(rays->find(expected), std::string::npos)
        << scene::nameOf(scene::kIsaNames, isa) << ": '" << *rays << "' lacks '" << expected << "'";
  }
}

}  // namespace
}  // namespace valo::reference
