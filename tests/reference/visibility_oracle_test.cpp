// The reference's visibility against the brute-force long double caster (brute_force_caster.hpp)
// on scenes that mix meshes with analytic shapes: the two held-out scenes where analytic shapes
// once showed through nearer meshes, then random scenes of meshes (shared and generated),
// spheres, planes and tori at random poses, overlapping and interpenetrating, with the camera
// inside and outside, under every cull mode. Each pixel's object id is checked in render() (the
// packets, one ray at a time, refinement off) and probe(); where the oracle decides the depth and
// value, probe() within 1e-9 relative in depth and 1e-11 in value, render()'s floats to rounding.
//
// VALO_ORACLE_SCENES=N runs N random scenes instead of the CI's list (a longer run prints the
// same figures: build/release/tests/valo_reference_tests --gtest_filter='VisibilityOracle.*').
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "reference/reference.hpp"
#include "scene/mesh_import.hpp"
#include "tests/reference/brute_force_caster.hpp"

namespace valo::reference {
namespace {

namespace fs = std::filesystem;
using oracle::LD;

scene::Object meshObject(std::string name, std::shared_ptr<const scene::Mesh> mesh) {
  scene::Object o;
  o.name = std::move(name);
  scene::MeshShape shape;
  shape.path = o.name;
  shape.mesh = std::move(mesh);
  o.shape = shape;
  o.material = {{0.08, 0.07, 0.06}, {0.6, 0.5, 0.4}, {0.4, 0.4, 0.4}, 30};
  return o;
}

std::shared_ptr<const scene::Mesh> sharedMesh(const std::string& file) {
  const fs::path path = fs::path(VALO_SHARED_MESHES) / file;
  if (!fs::exists(path))
    throw std::runtime_error(fmt::format("{} is missing: the public test meshes are read from {} beside the checkout",
                                         path.string(), fs::path(VALO_SHARED_MESHES).string()));
  return std::make_shared<const scene::Mesh>(scene::importMesh(path, {}).mesh);
}

scene::Object analytic(std::string name, scene::Shape shape) {
  scene::Object o;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.tessellation = scene::defaultTessellation(o.shape);
  o.material = {{0.05, 0.06, 0.07}, {0.3, 0.5, 0.7}, {0.5, 0.5, 0.5}, 60};
  return o;
}

scene::Scene baseScene() {
  scene::Scene s;
  s.camera.position = {0, 0, 5};
  s.camera.target = {0, 0, 0};
  s.camera.fovYDeg = 40;
  s.camera.width = 96, s.camera.height = 72;
  s.ambient = {0.1, 0.1, 0.1};
  s.lights = {scene::DirectionalLight{glm::normalize(glm::dvec3(-0.4, -0.8, -1)), {0.9, 0.9, 0.9}},
              scene::PointLight{{2, 3, 4}, {4, 4, 4}, {1, 0.1, 0.05}}};
  return s;
}

// Worst differences over every scene checked, for the figures a run prints.
struct Figures {
  std::size_t scenes = 0, pixels = 0, idChecked = 0, surfaceIds = 0, valueChecked = 0;
  double depth = 0, value = 0;
};
Figures figures;

// Checks one scene, at most `report` failures printed; returns the number of pixels that fail.
std::size_t checkAgainstOracle(const scene::Scene& s, const std::string& what, int report = 5) {
  const scene::Scene renderSpace = scene::sceneForFrame(s, 0, 0);
  const oracle::BruteForceCaster caster(renderSpace);
  ReferenceOptions options;
  options.aov = true;
  const Reference ref(s, options);
  const scene::Image image = ref.render().image;
  options.packets = false;
  const scene::Image single = renderReference(s, options).image;
  options.packets = true, options.refine = false;
  const scene::Image unrefined = renderReference(s, options).image;
  const int idChannel = image.channel("id"), zChannel = image.channel("Z");

  std::size_t failures = 0, covered = 0;
  const auto fail = [&](int x, int y, const std::string& message) {
    if (int(failures++) < report) ADD_FAILURE() << what << ", pixel " << x << "," << y << ": " << message;
  };
  for (int y = 0; y < s.camera.height; ++y)
    for (int x = 0; x < s.camera.width; ++x) {
      const oracle::Pixel o = caster.cast(x + 0.5L, y + 0.5L);
      const std::optional<Sample> p = ref.probe(x + 0.5, y + 0.5);
      covered += image.at(x, y, 3) > 0;
      ++figures.pixels;
      if (!o.objectCertain) continue;
      ++figures.idChecked;
      const int probed = p ? int(p->object) : -1;
      for (const auto& [name, img] :
           {std::pair{"render()", &image}, {"one ray at a time", &single}, {"unrefined", &unrefined}})
        if (const int id = int(img->at(x, y, idChannel)); id != o.object)
          fail(x, y, fmt::format("{} sees object {}, the oracle {}", name, id, o.object));
      if (probed != o.object) fail(x, y, fmt::format("probe() sees object {}, the oracle {}", probed, o.object));
      if (o.object < 0) continue;
      ++figures.surfaceIds;
      if (!o.valueCertain || !p) continue;
      ++figures.valueChecked;
      const double depth = double(std::abs((LD(p->t) - o.depth) / o.depth));
      double value = 0;
      for (int c = 0; c < 3; ++c) value = std::max(value, double(std::abs(LD(p->terms.total()[c]) - o.colour[c])));
      figures.depth = std::max(figures.depth, depth), figures.value = std::max(figures.value, value);
      if (depth > 1e-9)
        fail(x, y, fmt::format("depth {} against the oracle's {} (relative {:.2e})", p->t, double(o.depth), depth));
      if (value > 1e-11)
        fail(x, y,
             fmt::format("value differs by {:.2e} (object {}, {} face)", value, o.object, o.front ? "front" : "back"));
      if (image.at(x, y, zChannel) != float(p->t)) fail(x, y, "render()'s Z is not probe()'s depth");
      if (image.at(x, y, 0) != float(p->terms.total().x)) fail(x, y, "render()'s R is not probe()'s value");
    }
  EXPECT_EQ(ref.trace(), covered) << what << ": the hit stage alone hits what render() covers";
  ++figures.scenes;
  return failures;
}

// The held-out scenes: a cube in front of an analytic sphere, and a sphere behind Spot's neck.
TEST(VisibilityOracle, CubeHidesTheSphereBehindIt) {
  scene::Scene s = baseScene();
  scene::Object cube = meshObject("cube", sharedMesh("cube.obj"));
  cube.transform.scale = glm::dvec3(0.8);
  scene::Object sphere = analytic("sphere", scene::Sphere{{0, 0, -2}, 0.6});
  s.objects = {cube, sphere};
  EXPECT_EQ(checkAgainstOracle(s, "cube before a sphere"), 0u);
  // Not one pixel of the sphere shows where the cube is: the rasterized view's coverage.
  const scene::Image image = renderReference(s, {.aov = true}).image;
  std::size_t sphere0 = 0;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) sphere0 += image.at(x, y, image.channel("id")) == 1;
  EXPECT_EQ(sphere0, 0u) << "the sphere lies wholly behind the cube";
}

TEST(VisibilityOracle, SphereBehindSpotsNeck) {
  scene::Scene s = baseScene();
  s.camera.position = {0.2, 0.4, 3};
  s.camera.target = {0, 0.2, 0};
  scene::Object spot = meshObject("spot", sharedMesh("spot.obj"));
  spot.transform.rotateDeg = {0, -60, 0};
  scene::Object sphere = analytic("sphere", scene::Sphere{{0.05, 0.35, -0.6}, 0.35});
  s.objects = {spot, sphere};
  EXPECT_EQ(checkAgainstOracle(s, "sphere behind Spot"), 0u);
}

// Generated meshes: a closed blob (an icosphere pushed in and out), an open soup of randomly wound
// triangles, a closed tessellated torus.
std::shared_ptr<const scene::Mesh> blob(std::mt19937& rng) {
  scene::Mesh m = scene::tessellate(scene::Sphere{{0, 0, 0}, 1}, scene::IcosphereTessellation{2});
  std::uniform_real_distribution<double> phase(0, 6.283), amplitude(0, 0.25);
  const double a = amplitude(rng), px = phase(rng), py = phase(rng);
  for (glm::vec3& p : m.positions) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(p));
    p = glm::vec3(d * (1 + a * std::sin(3 * d.x + px) * std::cos(2 * d.y + py)));
  }
  return std::make_shared<const scene::Mesh>(std::move(m));
}

std::shared_ptr<const scene::Mesh> soup(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  scene::Mesh m;
  for (int t = 0; t < 24; ++t) {
    const glm::dvec3 c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) {
      m.positions.push_back(glm::vec3(c + 0.5 * glm::dvec3(u(rng), u(rng), u(rng))));
      m.normals.push_back(glm::vec3(glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + glm::dvec3(0, 0, 1e-3))));
    }
    m.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  return std::make_shared<const scene::Mesh>(std::move(m));
}

scene::Scene randomScene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), sym(-1, 1);
  const auto between = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  const auto direction = [&] {
    return glm::normalize(glm::dvec3(sym(rng), sym(rng), sym(rng)) + glm::dvec3(0, 1e-6, 0));
  };
  scene::Scene s = baseScene();
  s.camera.width = 40, s.camera.height = 30;
  s.camera.fovYDeg = between(30, 70);
  s.camera.near = between(0.05, 0.6);
  s.camera.far = between(4, 30);
  s.lightingModel = u(rng) < 0.5 ? scene::LightingModel::Phong : scene::LightingModel::BlinnPhong;
  const scene::CullMode modes[] = {scene::CullMode::Back, scene::CullMode::Front, scene::CullMode::None};
  const auto place = [&](scene::Object& o) {
    o.transform.translate = 1.2 * glm::dvec3(sym(rng), sym(rng), sym(rng));
    o.transform.rotateDeg = {between(0, 360), between(0, 360), between(0, 360)};
    o.transform.scale = {between(0.5, 1.4), between(0.5, 1.4), between(0.5, 1.4)};
    o.visibility = {modes[rng() % 3], u(rng) < 0.5};
    o.material.shininess = between(2, 120);
  };
  const int count = 2 + int(rng() % 4);
  for (int i = 0; i < count; ++i) {
    scene::Object o;
    const std::string name = fmt::format("o{}", i);
    switch (rng() % 6) {
      case 0:
        o = analytic(name, scene::Sphere{{0, 0, 0}, between(0.3, 0.9)});
        break;
      case 1:
        o = analytic(name, scene::Plane{{0, 0, 0}, direction(), {between(0.5, 3), between(0.5, 3)}});
        break;
      case 2:
        o = analytic(name, scene::Torus{{0, 0, 0}, direction(), between(0.5, 0.9), between(0.1, 0.35)});
        break;
      case 3:
        o = meshObject(name, blob(rng));
        break;
      case 4:
        o = meshObject(name, soup(rng));
        break;
      default: {
        scene::Object t = analytic(name, scene::Torus{{0, 0, 0}, direction(), 0.7, 0.25});
        o = meshObject(
            name, std::make_shared<const scene::Mesh>(scene::tessellate(std::get<scene::Torus>(t.shape), {16, 8})));
      }
    }
    place(o);
    s.objects.push_back(o);
  }
  if (seed % 8 == 0) {  // now and then a shared mesh, among the generated ones
    static const std::shared_ptr<const scene::Mesh> shared[] = {sharedMesh("spot.obj"), sharedMesh("suzanne.obj"),
                                                                sharedMesh("cube.obj")};
    scene::Object o = meshObject("shared", shared[seed / 8 % 3]);
    place(o);
    s.objects.push_back(o);
  }
  // The camera outside everything, or inside the first object (a sphere or blob at the origin).
  const double distance = between(2.5, 7);
  s.camera.position = distance * direction();
  s.camera.target = 0.5 * glm::dvec3(sym(rng), sym(rng), sym(rng));
  if (u(rng) < 0.2) {
    scene::Object& first = s.objects.front();
    first.shape =
        std::holds_alternative<scene::MeshShape>(first.shape) ? first.shape : scene::Shape(scene::Sphere{{0, 0, 0}, 1});
    first.tessellation = scene::defaultTessellation(first.shape);
    s.camera.position = first.transform.translate + 0.2 * direction();
  }
  return s;
}

TEST(VisibilityOracle, RandomMixedScenes) {
  const char* env = std::getenv("VALO_ORACLE_SCENES");
  const unsigned scenes = env ? unsigned(std::strtoul(env, nullptr, 10)) : 200;
  figures = {};
  std::size_t failing = 0;
  for (unsigned seed = 1; seed <= scenes && failing < 5; ++seed)
    failing += checkAgainstOracle(randomScene(seed), fmt::format("random scene {}", seed), 3) > 0;
  EXPECT_EQ(failing, 0u) << "scenes where the reference and the oracle disagree";
  EXPECT_GT(double(figures.valueChecked), 0.9 * double(figures.surfaceIds))
      << "the oracle decides the value of too few of the surface pixels whose object it decides";
  std::cout << fmt::format(
      "oracle: {} scenes, {} pixels, {} ids and {} values checked; worst depth {:.2e} relative, "
      "worst value {:.2e}\n",
      figures.scenes, figures.pixels, figures.idChecked, figures.valueChecked, figures.depth, figures.value);
}

}  // namespace
}  // namespace valo::reference
