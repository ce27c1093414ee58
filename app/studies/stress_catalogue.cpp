#include "app/studies/stress_catalogue.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <tuple>

#include <fmt/format.h>

#include "scene/atomic_file.hpp"
#include "scene/scene_file.hpp"
#include "scene/tessellation.hpp"

namespace valo::studies {
namespace {

namespace fs = std::filesystem;
using realtime::Shading;

scene::Object object(std::string name, scene::Shape shape, const scene::Material& material) {
  scene::Object o;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.material = material;
  o.tessellation = scene::defaultTessellation(o.shape);
  return o;
}

scene::Material material(const glm::dvec3& kd, double ks, double shininess) {
  return {kd, kd, glm::dvec3(ks), shininess};
}

scene::Camera camera(const glm::dvec3& position, const glm::dvec3& target, int width = 160, int height = 120) {
  scene::Camera c;
  c.position = position, c.target = target;
  c.fovYDeg = 36;
  c.width = width, c.height = height;
  c.near = 0.1, c.far = 100;
  return c;
}

// The thesis' sphere with a second, point light (no attenuation, so that scaling the scene keeps
// the image).
scene::Scene sphereScene() {
  scene::Scene s;
  s.camera = camera({0, 0, 4}, {0, 0, 0});
  s.ambient = {0.1, 0.1, 0.1};
  s.lights = {scene::DirectionalLight{{-1, -1, -1.5}, {1, 1, 1}}, scene::PointLight{{2, 3, 4}, {0.5, 0.5, 0.5}}};
  scene::Object ball = object("sphere", scene::Sphere{{0, 0, 0}, 1}, material({0.75, 0.12, 0.1}, 0.6, 30));
  ball.tessellation = scene::UvSphereTessellation{32, 16};
  s.objects = {ball};
  return s;
}

// A 2 x 2 floor seen from above and in front, lit by one directional light.
scene::Scene floorScene(const glm::dvec3& lightDirection) {
  scene::Scene s;
  s.camera = camera({0, 1.6, 1.6}, {0, 0, 0});
  s.ambient = {0.05, 0.05, 0.05};
  s.lights = {scene::DirectionalLight{lightDirection, {1, 1, 1}}};
  scene::Object floor = object("floor", scene::Plane{{0, 0, 0}, {0, 1, 0}, {2, 2}}, material({0.7, 0.7, 0.7}, 0.3, 20));
  floor.tessellation = scene::PlaneTessellation{8};
  s.objects = {floor};
  return s;
}

// The scene moved by `offset` (camera, lights, objects), or scaled about the origin by `scale`
// (positions, sizes and the clipping planes).
scene::Scene moved(scene::Scene s, const glm::dvec3& offset, double scale = 1) {
  s.camera.position = s.camera.position * scale + offset;
  s.camera.target = s.camera.target * scale + offset;
  s.camera.near *= scale, s.camera.far *= scale;
  for (scene::Light& light : s.lights)
    if (auto* p = std::get_if<scene::PointLight>(&light)) p->position = p->position * scale + offset;
  for (scene::Object& o : s.objects) {
    o.transform.translate = o.transform.translate * scale + offset;
    o.transform.scale *= scale;
  }
  return s;
}

// A panel and a torus side by side (neither covers the other: where two objects meet in the
// image, the rasterizer's snapped edges and the ray-cast may give a pixel to different objects)
// under a directional light, written as scene-file text with every direction (the light's, the
// panel's normal, the torus' axis, the camera's up) multiplied by `k`, and read by the scene
// loader: directions are scale-free, so every k must give the same image. The torus is diffuse:
// at its terminator float cannot decide the sign of N·L, and a specular term there would switch
// on or off (StressBounds::specularGate), which is not what these cases measure.
scene::Scene directionsScene(double k) {
  const auto v = [k](double x, double y, double z) {
    return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x * k, y * k, z * k);
  };
  const std::string text = fmt::format(R"({{
  "camera": {{"position": [0, 0, 5], "target": [0, 0, 0], "up": {}, "fov_y_deg": 40, "width": 160, "height": 120}},
  "ambient": [0.05, 0.05, 0.05],
  "lights": [{{"type": "directional", "direction": {}, "intensity": [1, 1, 1]}}],
  "objects": [
    {{"name": "panel", "shape": {{"type": "plane", "center": [1.1, 0, 0], "normal": {}, "size": 1.2}},
     "tessellation": {{"segments": 8}}, "material": {{"kd": [0.5, 0.5, 0.5], "ks": [0.3, 0.3, 0.3], "shininess": 10}}}},
    {{"name": "ring", "shape": {{"type": "torus", "center": [-1.1, 0, 0], "axis": {}, "major_radius": 0.6, "minor_radius": 0.15}},
     "material": {{"kd": [0.2, 0.7, 0.3]}}}}
  ]
}})",
                                       v(0, 1, 0), v(-1, -1, -1.5), v(0.2, 0.3, 1), v(0.3, 1, 0.5));
  return scene::parseScene(text, fmt::format("directions-x{:g}.json", k), scene::DataPath());
}

StressCase make(std::string category, std::string name, std::string description, scene::Scene scene) {
  StressCase c;
  c.category = std::move(category);
  c.name = std::move(name);
  c.description = std::move(description);
  c.scene = std::move(scene);
  return c;
}

// --- Mesh files: a height field y = h(x, z) over [-1, 1]^2, written as OBJ with analytic normals,
// in the variants the mesh cases need. ---

constexpr int kGrid = 16;

double height(double x, double z) { return 0.15 * std::sin(3 * x) * std::cos(2 * z); }
glm::dvec3 heightNormal(double x, double z) {
  return glm::normalize(
      glm::dvec3(-0.45 * std::cos(3 * x) * std::cos(2 * z), 1, 0.3 * std::sin(3 * x) * std::sin(2 * z)));
}

struct ObjWriter {
  std::string text;
  int vertices = 0;

  int vertex(const glm::dvec3& p, const glm::dvec3& normal) {
    text +=
        fmt::format("v {:.9g} {:.9g} {:.9g}\nvn {:.9g} {:.9g} {:.9g}\n", p.x, p.y, p.z, normal.x, normal.y, normal.z);
    return ++vertices;  // OBJ indices start at 1
  }
  // Counter-clockwise seen from above (+y), the front of the height field.
  void face(int a, int b, int c) { text += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", a, b, c); }
};

enum class MeshVariant { Clean, Degenerate, DuplicateVertices, ZeroNormals, NonUnitNormals };

std::string heightFieldObj(MeshVariant variant) {
  ObjWriter w;
  w.text = "# valo stress: height field y = 0.15 sin(3x) cos(2z)\n";
  const auto at = [](int i) { return -1 + 2.0 * i / kGrid; };
  const auto point = [&](int i, int j) { return glm::dvec3(at(i), height(at(i), at(j)), at(j)); };
  int counter = 0;
  // Each grid vertex once (twice for DuplicateVertices: faces alternate between the copies).
  std::vector<int> id((kGrid + 1) * (kGrid + 1)), copy(id.size());
  for (int j = 0; j <= kGrid; ++j)
    for (int i = 0; i <= kGrid; ++i) {
      glm::dvec3 n = heightNormal(at(i), at(j));
      if (variant == MeshVariant::ZeroNormals && counter % 7 == 3) n = glm::dvec3(0);
      // 1e30 and 1e-30 square beyond float's range (and 1e-30 is below its smallest normal).
      if (variant == MeshVariant::NonUnitNormals) n *= std::array{1e3, 1e-3, 1e-18, 1e30, 1e-30}[counter % 5];
      ++counter;
      id[j * (kGrid + 1) + i] = w.vertex(point(i, j), n);
      copy[j * (kGrid + 1) + i] =
          variant == MeshVariant::DuplicateVertices ? w.vertex(point(i, j), n) : id[j * (kGrid + 1) + i];
    }
  for (int j = 0; j < kGrid; ++j)
    for (int i = 0; i < kGrid; ++i) {
      const bool alt = (i + j) % 2;
      const std::vector<int>& v = alt ? copy : id;
      // Corners a (i, j), b (i, j+1), c (i+1, j+1), d (i+1, j): counter-clockwise seen from +y.
      const int a = v[j * (kGrid + 1) + i], b = v[(j + 1) * (kGrid + 1) + i], c = v[(j + 1) * (kGrid + 1) + i + 1],
                d = v[j * (kGrid + 1) + i + 1];
      if (variant != MeshVariant::Degenerate) {
        w.face(a, b, c), w.face(a, c, d);
        continue;
      }
      // A sliver: m sits 1e-6 inside the cell from the midpoint of edge a-b, so (a, b, m) is a
      // triangle 1e-6 high; three more triangles cover the rest. Then two zero-area triangles:
      // one with a repeated corner and one with three collinear corners (on the diagonal a-c).
      const glm::dvec3 pa = point(i, j), pb = point(i, j + 1), pc = point(i + 1, j + 1);
      const glm::dvec3 ab = (pa + pb) / 2.0, ac = (pa + pc) / 2.0;
      const int m = w.vertex(ab + glm::dvec3(1e-6, 0, 0), heightNormal(ab.x, ab.z));
      w.face(a, b, m), w.face(m, b, c), w.face(m, c, d), w.face(a, m, d);
      w.face(a, a, c);
      w.face(a, w.vertex(ac, heightNormal(ac.x, ac.z)), c);
    }
  return w.text;
}

// A scene around one height-field file, loaded through the scene loader (import, welding, normal
// checks).
scene::Scene heightFieldScene(const fs::path& meshDir, const std::string& name, MeshVariant variant) {
  const fs::path file = meshDir / (name + ".obj");
  scene::writeTextAtomically(file, heightFieldObj(variant));
  const std::string json = fmt::format(R"({{
  "camera": {{"position": [0, 2, 2.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 40,
             "width": 160, "height": 120, "near": 0.1, "far": 100}},
  "ambient": [0.05, 0.05, 0.05],
  "lights": [{{"type": "directional", "direction": [-1, -1.5, -0.5], "intensity": [1, 1, 1]}},
             {{"type": "point", "position": [0.5, 1, 1], "intensity": [0.4, 0.4, 0.4]}}],
  "objects": [{{"name": "field", "shape": {{"type": "mesh", "path": "{}"}},
               "material": {{"kd": [0.3, 0.6, 0.3], "ks": [0.4, 0.4, 0.4], "shininess": 25}}}}]
}})",
                                       file.filename().string());
  return scene::parseScene(json, meshDir / (name + ".json"), scene::DataPath(std::vector<fs::path>{}));
}

// Appends `c`; returns it, for its bounds to be set.
StressCase& add(std::vector<StressCase>& cases, StressCase c) { return cases.emplace_back(std::move(c)); }

// Grazing light and a view to the horizon.
void grazingCases(std::vector<StressCase>& cases) {
  // Grazing light: N.L = s exactly on the floor (normal +y) for a light travelling along
  // (-sqrt(1 - s^2), -s, 0); tangent (s = 0) and behind it (s < 0).
  for (const double s : {1e-3, 1e-5, 1e-7, 0.0, -1e-7}) {
    const std::string which = s > 0 ? fmt::format("N.L = {:g}", s) : s == 0 ? "exactly tangent" : "behind by 1e-7";
    add(cases, make("grazing",
                    s > 0    ? fmt::format("grazing-light-{:g}", s)
                    : s == 0 ? "light-tangent"
                             : "light-behind-1e-7",
                    "directional light " + which + " on a floor", floorScene({-std::sqrt(1 - s * s), -s, 0})));
  }
  add(cases, make("grazing", "light-behind", "directional light from below the floor", floorScene({0.3, 1, 0.2})));
  {
    // A floor to the horizon, 0.1 below the camera: N.V = 0.1 / distance. The camera is tilted up
    // so that the centres of row 60 run 1e-7 rad below the horizon, meeting the floor 1e6 away
    // with N.V = 1e-7; near 0.1 and far 4e6 make it a near/far ratio of 4e7 too.
    const double t = std::tan(glm::radians(18.0));
    const double v = (1 - 2 * 60.5 / 120) * t, u = (2 * 80.5 / 160 - 1) * t * 160 / 120;
    const double pitch = std::atan(-v) - std::asin(1e-7 * std::sqrt(1 + u * u + v * v) / std::sqrt(1 + v * v));
    scene::Scene s;
    s.camera = camera({0, 0.1, 0}, {0, 0.1 + std::sin(pitch), -std::cos(pitch)});
    s.camera.far = 4e6;
    s.ambient = {0.05, 0.05, 0.05};
    s.lights = {scene::DirectionalLight{{0.2, -1, -0.5}, {1, 1, 1}}};
    scene::Object floor =
        object("floor", scene::Plane{{0, 0, 0}, {0, 1, 0}, {1e7, 1e7}}, material({0.7, 0.7, 0.7}, 0.3, 20));
    floor.tessellation = scene::PlaneTessellation{16};
    s.objects = {floor};
    StressCase& c = add(cases, make("grazing", "view-to-horizon",
                                    "a floor from under the camera to the far plane: N.V from 1 down to 1e-7", s));
    // The far plane clips the floor 2.5e-8 rad below the horizon: row 60's centres lie 1.4e-5 px
    // from that edge. A driver's snapped clip vertex moves it by up to 1/512 px, across which the
    // floor's distance runs from 1e4 to 4e6, and a driver extrapolates the perspective weights of a
    // centre its snapped triangle covers (valo's rasterizer clamps them, docs/stress.md): that
    // row (lavapipe covers it, Gouraud 0.17 off; llvmpipe does not) may take any colour of the
    // floor's, at most k_a I_a + k_d + k_s = 1.05 from the reference's.
    c.bounds.driverOutliers = 160;
    c.bounds.outlierMax = 1.05;
  }
}

void shininessCases(std::vector<StressCase>& cases) {
  // Shininess: pow underflow, and a highlight narrower than a pixel. The exponent multiplies the
  // float rounding of the specular base (~2^-24 relative): n * 2^-22 is the slack it needs.
  for (const double n : {1.0, 10.0, 100.0, 1e3, 1e4, 1e5}) {
    scene::Scene s = sphereScene();
    s.objects[0].material.shininess = n;
    StressCase& c =
        add(cases, make("shininess", fmt::format("shininess-{:g}", n), fmt::format("Phong, n = {:g}", n), s));
    c.bounds.realtime = std::max(2e-4, 0.6 * n * 0x1p-22);
    c.bounds.floatEvaluation = std::max(1e-5, 0.6 * n * 0x1p-22);
  }
  for (const double n : {1e4, 1e5}) {
    scene::Scene s = sphereScene();
    s.lightingModel = scene::LightingModel::BlinnPhong;
    s.objects[0].material.shininess = n;
    StressCase& c = add(
        cases, make("shininess", fmt::format("blinn-shininess-{:g}", n), fmt::format("Blinn-Phong, n = {:g}", n), s));
    c.bounds.realtime = std::max(2e-4, 0.6 * n * 0x1p-22);
    c.bounds.floatEvaluation = std::max(1e-5, 0.6 * n * 0x1p-22);
  }
}

void halfVectorCases(std::vector<StressCase>& cases) {
  // L = -V: a floor seen from its back, lit from behind along the viewing axis; at the centre pixel
  // of the odd-sized image (and the floor's centre vertex) L + V = 0 exactly.
  for (const double tilt : {0.0, 1e-7}) {
    scene::Scene s;
    s.camera = camera({0, 0, 3}, {0, 0, 0}, 161, 121);
    s.lightingModel = scene::LightingModel::BlinnPhong;
    s.ambient = {0.05, 0.05, 0.05};
    s.lights = {scene::DirectionalLight{{tilt, 0, 1}, {1, 1, 1}}};
    scene::Object back = object("back", scene::Plane{{0, 0, 0}, {0, 0, -1}, {2, 2}}, material({0.7, 0.7, 0.7}, 0.5, 1));
    back.tessellation = scene::PlaneTessellation{8};
    back.visibility.cull = scene::CullMode::None;  // seen from its back, which the default culls
    s.objects = {back};
    add(cases, make("half-vector", tilt == 0 ? "l-equals-minus-v" : "l-nearly-minus-v",
                    tilt == 0 ? "Blinn-Phong (n = 1) with L = -V exactly at the centre pixel: H undefined"
                              : "Blinn-Phong (n = 1) with L = -V but for 1e-7 rad: |L + V| = 1e-7",
                    s));
  }
}

void farFromOriginCases(std::vector<StressCase>& cases) {
  // Far from the origin and scaled: the same image as at the origin.
  add(cases, make("far-from-origin", "origin",
                  "the sphere scene at the origin (what the moved and scaled cases must match)", sphereScene()));
  for (const double d : {1e4, 1e6, 1e7}) {
    StressCase& c = add(cases, make("far-from-origin", fmt::format("translated-{:g}", d),
                                    fmt::format("the whole scene moved {:g} from the origin", d),
                                    moved(sphereScene(), d * glm::dvec3(0.7316829, -0.4182736, 0.5381904))));
    c.invariantTo = "origin";
    c.bounds.invariance = 1e-6;  // render space is the same scene to double precision
  }
  for (const double k : {1e-4, 1e4}) {
    StressCase& c =
        add(cases, make("far-from-origin", fmt::format("scaled-{:g}", k),
                        fmt::format("the whole scene scaled by {:g}", k), moved(sphereScene(), glm::dvec3(0), k)));
    c.invariantTo = "origin";
    // Scaled float vertices round differently from the unscaled ones: the two frames are float
    // renderings of slightly different inputs, held to the realtime budget.
    c.bounds.invariance = 2e-4;
  }
}

void directionCases(std::vector<StressCase>& cases) {
  // Directions whose squared length overflows or underflows double (|v|^2 of 1e154 is inf, of
  // 1e-300 is 0): the scene loader normalizes them by their largest component, so each renders
  // as the unit-length scene, to the last bit of the direction (docs/stress.md).
  add(cases, make("directions", "unit-directions",
                  "light direction, panel normal, torus axis and camera up of unit magnitude", directionsScene(1)));
  for (const double k : {1e154, 1e300, 1e-300}) {
    StressCase& c =
        add(cases, make("directions", fmt::format("directions-x{:g}", k),
                        fmt::format("every direction of the scene file multiplied by {:g}", k), directionsScene(k)));
    c.invariantTo = "unit-directions";
    c.bounds.invariance = 1e-6;  // the directions agree to an ulp or two
  }
}

void pointLightCases(std::vector<StressCase>& cases) {
  // A point light on the floor, and 1e-9 above it, at the point the centre pixel of the odd-sized
  // image sees (the floor is shifted so that no vertex lies there). Both are below float's
  // position resolution at that distance (|P| 2^-24 ~ 1.3e-7), and on the surface N.L has no
  // limit: at that one pixel the renderers cannot agree, and the bound is the value's physical
  // range (k_d I + k_s I = 1). Around it the light lies nearly in the floor's plane, where the
  // sign of N.L decides whether the specular term is there (StressBounds::specularGate).
  for (const double h : {0.0, 1e-9}) {
    scene::Scene s = floorScene({0, -1, 0});
    s.camera.width = 161, s.camera.height = 121;
    std::get<scene::Plane>(s.objects[0].shape).center = {0.0173, 0, -0.0291};
    s.lights = {scene::PointLight{{0, h, 0}, {1, 1, 1}}};
    StressCase& c = add(cases, make("point-light", h == 0 ? "point-light-on-surface" : "point-light-1e-9-above",
                                    h == 0 ? "a point light exactly on the floor, where the centre pixel's ray meets it"
                                           : "a point light 1e-9 above the floor, over the centre pixel's hit",
                                    s));
    c.bounds.outliers = 1;
    c.bounds.outlierMax = 1;
    c.bounds.specularGate = true;
  }
}

// HDR: intensities far above 1.
void hdrCases(std::vector<StressCase>& cases) {
  scene::Scene s = sphereScene();
  s.ambient = {100, 100, 100};
  for (scene::Light& l : s.lights) std::visit([](auto& light) { light.intensity = glm::dvec3(1e4); }, l);
  add(cases, make("hdr", "intensity-1e4", "both lights at intensity 1e4, ambient 100 (HDR)", s));
}

// Mesh files written into `meshDir` and imported like a user's.
void meshCases(std::vector<StressCase>& cases, const fs::path& meshDir, bool large) {
  fs::create_directories(meshDir);
  add(cases, make("mesh", "mesh-clean",
                  "a height field OBJ with unit normals (what the other mesh cases are measured against)",
                  heightFieldScene(meshDir, "mesh-clean", MeshVariant::Clean)));
  add(cases, make("mesh", "mesh-degenerate-and-sliver",
                  "the height field with a 1e-6-high sliver and two zero-area triangles per cell",
                  heightFieldScene(meshDir, "mesh-degenerate-and-sliver", MeshVariant::Degenerate)));
  StressCase& duplicates =
      add(cases, make("mesh", "mesh-duplicate-vertices",
                      "every vertex written twice, the faces alternating between the copies",
                      heightFieldScene(meshDir, "mesh-duplicate-vertices", MeshVariant::DuplicateVertices)));
  duplicates.invariantTo = "mesh-clean";
  add(cases,
      make("mesh", "mesh-zero-normals", "every 7th vertex normal (0, 0, 0): valo generates the mesh's normals instead",
           heightFieldScene(meshDir, "mesh-zero-normals", MeshVariant::ZeroNormals)));
  StressCase& nonUnit =
      add(cases, make("mesh", "mesh-non-unit-normals", "vertex normals of length 1e3, 1e-3, 1e-18, 1e30 and 1e-30",
                      heightFieldScene(meshDir, "mesh-non-unit-normals", MeshVariant::NonUnitNormals)));
  nonUnit.invariantTo = "mesh-clean";
  if (large) {
    // A 3163 x 1581 UV sphere: 10.0M triangles. The memory bound is 300 B per triangle: the mesh
    // (24 B), the reference's copy, welding, adjacency and Embree's BVH, the rasterizer's
    // clip-space vertices and set-up triangles, and the GL buffers.
    StressCase& c =
        add(cases, make("mesh", "mesh-10m-triangles", "the sphere tessellated into 10.0M triangles", sphereScene()));
    c.segments = 3163;
    c.techniques = {Shading::Phong};
    c.bounds.peakMiB = 300.0 * 9995080 / (1 << 20);
  }
}

void depthCases(std::vector<StressCase>& cases) {
  // Depth: near/far = 1e6 with two surfaces crossing, and triangles crossing the near plane.
  {
    scene::Scene s = sphereScene();
    s.camera.near = 1e-4, s.camera.far = 100;
    scene::Object slab = object("slab", scene::Plane{{0, -0.2, 0}, glm::normalize(glm::dvec3(0, 1, 0.4)), {3, 3}},
                                material({0.2, 0.3, 0.7}, 0.2, 10));
    slab.tessellation = scene::PlaneTessellation{6};
    s.objects.push_back(slab);
    add(cases,
        make("depth", "near-far-1e6", "near 1e-4, far 100: a tilted plane through the sphere, 32-bit float depth", s));
  }
  {
    scene::Scene s = floorScene({-0.4, -1, -0.6});
    s.camera = camera({0, 0.5, 1}, {0, 0.2, -1});
    std::get<scene::Plane>(s.objects[0].shape).size = {20, 20};
    s.objects[0].tessellation = scene::PlaneTessellation{4};
    add(cases,
        make("depth", "crossing-near-plane", "a 20 x 20 floor of 5 x 5 cells running under and behind the camera", s));
  }
}

void visibilityCases(std::vector<StressCase>& cases) {
  // Visibility (docs/conventions.md, "Visibility"): meshes and analytic shapes in front of and
  // through each other, and views of the inside of closed objects, under each cull mode. Beyond
  // the usual checks, the exact reference must see what its 512-segment ray-cast sees, and each
  // frame what its technique's ray-cast sees, at every pixel off an object's boundary.
  const auto visibility = [&](const std::string& name, const std::string& description, scene::Scene s,
                              scene::CullMode cull, bool twoSided) {
    for (scene::Object& o : s.objects) o.visibility = {cull, twoSided};
    add(cases, make("visibility", name, description, std::move(s))).visibilitySegments = 512;
  };
  const auto meshOf = [](std::string name, scene::Mesh mesh, const scene::Material& m, const glm::dvec3& at) {
    scene::MeshShape shape;
    shape.path = name;
    shape.mesh = std::make_shared<const scene::Mesh>(std::move(mesh));
    scene::Object o = object(std::move(name), shape, m);
    o.transform.translate = at;
    return o;
  };
  {
    scene::Scene s = sphereScene();
    s.objects.push_back(meshOf("ball-mesh",
                               scene::tessellate(scene::Sphere{{0, 0, 0}, 0.45}, scene::IcosphereTessellation{3}),
                               material({0.2, 0.5, 0.3}, 0.4, 40), {-0.5, 0.3, 1.1}));
    scene::Mesh ring =
        scene::tessellate(scene::Torus{{0, 0, 0}, glm::normalize(glm::dvec3(0.3, 1, 0.2)), 1.0, 0.15}, {64, 24});
    s.objects.push_back(meshOf("ring-mesh", std::move(ring), material({0.75, 0.6, 0.15}, 0.5, 30), {0, 0, 0}));
    visibility("mesh-before-and-through-sphere", "a mesh ball before the analytic sphere, a mesh ring through it", s,
               scene::CullMode::Back, false);
  }
  {
    scene::Scene s = sphereScene();
    s.camera = camera({0, 0, 1.05}, {0, 0, 0});
    s.camera.fovYDeg = 60, s.camera.near = 0.3;
    std::get<scene::Sphere>(s.objects[0].shape).radius = 0.9;
    s.objects.push_back(object("wall", scene::Plane{{0, 0, -2}, {0, 0, 1}, {8, 8}}, material({0.3, 0.6, 0.3}, 0, 1)));
    for (const auto& [cull, twoSided, suffix] : {std::tuple{scene::CullMode::Back, false, "back"},
                                                 {scene::CullMode::Front, true, "front-two-sided"},
                                                 {scene::CullMode::None, true, "none-two-sided"}})
      visibility(fmt::format("sphere-opened-by-near-{}", suffix),
                 fmt::format("a sphere 0.15 from the eye, opened by the near plane, a wall behind; cull {}", suffix), s,
                 cull, twoSided);
  }
  {
    scene::Scene s = sphereScene();
    s.camera = camera({0.2, 0.1, 0.5}, {0.2, 0.05, -0.5});
    s.camera.fovYDeg = 60;
    s.objects = {meshOf("room", scene::tessellate(scene::Sphere{{0, 0, 0}, 2}, scene::IcosphereTessellation{3}),
                        material({0.6, 0.6, 0.5}, 0.2, 10), {0, 0, 0}),
                 object("ball", scene::Sphere{{0.3, -0.2, -0.9}, 0.35}, material({0.7, 0.3, 0.2}, 0.5, 30))};
    s.lights.push_back(scene::DirectionalLight{{0.4, 0.2, 1}, {0.5, 0.5, 0.5}});
    visibility("inside-closed-mesh-back", "the eye inside a closed mesh, a sphere in it; back faces culled", s,
               scene::CullMode::Back, false);
    visibility("inside-closed-mesh-none", "the eye inside a closed mesh, a sphere in it; nothing culled, two-sided", s,
               scene::CullMode::None, true);
  }
  {
    scene::Scene s = sphereScene();
    s.camera = camera({0, 0.3, 3}, {0, 0.2, 0});
    s.camera.far = 3.1;
    s.objects.push_back(
        object("ring", scene::Torus{{1.2, 0, -0.3}, {0, 0, 1}, 0.5, 0.18}, material({0.2, 0.3, 0.8}, 0.4, 30)));
    visibility("cut-by-far", "a sphere and a torus cut by the far plane", s, scene::CullMode::Back, false);
  }
  {
    scene::Mesh grid = scene::tessellate(scene::Plane{{0, 0, 0}, {0, 0, 1}, {2.4, 2.4}}, scene::PlaneTessellation{6});
    for (std::size_t t = 0; t < grid.triangles.size(); t += 2) std::swap(grid.triangles[t].y, grid.triangles[t].z);
    scene::Scene s = sphereScene();
    s.camera = camera({0.4, 0.6, 2.5}, {0, 0, 0});
    s.objects = {meshOf("grid", std::move(grid), material({0.6, 0.5, 0.3}, 0.3, 20), {0, 0, 0}),
                 object("wall", scene::Plane{{0, 0, -2}, {0, 0, 1}, {8, 8}}, material({0.3, 0.6, 0.3}, 0, 1))};
    s.lights.push_back(scene::DirectionalLight{{0.4, 0.2, 1}, {0.5, 0.5, 0.5}});
    visibility("inconsistent-winding-back", "an open grid wound both ways before a wall; back faces culled", s,
               scene::CullMode::Back, false);
    visibility("inconsistent-winding-none", "an open grid wound both ways before a wall; nothing culled, two-sided", s,
               scene::CullMode::None, true);
  }
}

}  // namespace

std::vector<StressCase> stressCatalogue(const fs::path& meshDir, bool large) {
  std::vector<StressCase> cases;
  grazingCases(cases);
  shininessCases(cases);
  halfVectorCases(cases);
  farFromOriginCases(cases);
  directionCases(cases);
  pointLightCases(cases);
  hdrCases(cases);
  meshCases(cases, meshDir, large);
  depthCases(cases);
  visibilityCases(cases);
  return cases;
}

}  // namespace valo::studies
