#include "scene/scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "scene/error.hpp"

#include "scene/unit_vector.hpp"
#include "scene/vertex_normals.hpp"

namespace valo::scene {

Tessellation effectiveTessellation(const Object& object, int segments) {
  return segments > 0 ? tessellationForSegments(object.shape, segments) : object.tessellation;
}

long long objectTriangles(const Object& object, int segments) {
  if (const auto* mesh = std::get_if<MeshShape>(&object.shape))
    return static_cast<long long>(mesh->mesh->triangles.size());
  return triangleCount(effectiveTessellation(object, segments));
}

Mesh objectMesh(const Object& object, int segments) {
  const Tessellation t = effectiveTessellation(object, segments);
  // An analytic shape is tessellated about its own centre, which is added back in double below:
  // float vertices far from the origin would be rounded to their ulp (0.5 at 1e7) before the
  // transform could bring them near the eye.
  glm::dvec3 center(0);
  Mesh mesh = std::visit(
      [&](const auto& shape) -> Mesh {
        using S = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<S, MeshShape>) {
          return *shape.mesh;
        } else {
          S centered = shape;
          center = std::exchange(centered.center, glm::dvec3(0));
          return std::visit(
              [&](const auto& tess) -> Mesh {
                if constexpr (requires { tessellate(centered, tess); })
                  return tessellate(centered, tess);
                else
                  return Mesh{};  // the parser only pairs a shape with its own tessellations
              },
              t);
        }
      },
      object.shape);

  const glm::dmat4 worldFromObject = object.transform.worldFromObject();
  const glm::dmat3 normalFromObject = object.transform.normalWorldFromObject();
  for (glm::vec3& p : mesh.positions) p = glm::vec3(worldFromObject * glm::dvec4(glm::dvec3(p) + center, 1.0));
  for (glm::vec3& n : mesh.normals) n = glm::vec3(unitVector(normalFromObject * glm::dvec3(n)));
  if (object.vertexNormals == VertexNormals::FaceAverage) {
    // Of the faces as drawn (world space). An analytic shape is smooth: no edge of its
    // tessellation is a crease. A mesh keeps its own creases.
    const auto* shape = std::get_if<MeshShape>(&object.shape);
    mesh = faceAverageNormals(mesh, shape ? shape->options.creaseAngleDeg : 180);
  }
  return mesh;
}

namespace {

// The largest render-space coordinate the renderers accept. The rasterizers work in float and
// square coordinate differences (|V|², |L|², the normal of a triangle): (2e18)² · 3 ≈ 1.2e37
// stays below float's 3.4e38, with room for products of two such terms' components. Beyond it a
// scene rendered blank or ambient-only with exit 0.
constexpr double kMaxRenderCoordinate = 1e18;

// A box around the object in world space: its shape's box in object space, transformed.
Bounds worldBounds(const Object& object) {
  Bounds local;
  std::visit(
      [&](const auto& shape) {
        using S = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<S, MeshShape>) {
          local = shape.mesh->bounds();
        } else {
          double extent = 0;
          if constexpr (std::is_same_v<S, Sphere>) extent = shape.radius;
          if constexpr (std::is_same_v<S, Plane>) extent = 0.5 * std::max(shape.size.x, shape.size.y);
          if constexpr (std::is_same_v<S, Torus>) extent = shape.majorRadius + shape.minorRadius;
          local.extend(shape.center - extent), local.extend(shape.center + extent);
        }
      },
      object.shape);
  Bounds world;
  if (local.empty()) return world;
  const glm::dmat4 worldFromObject = object.transform.worldFromObject();
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p((c & 1) ? local.max.x : local.min.x, (c & 2) ? local.max.y : local.min.y,
                       (c & 4) ? local.max.z : local.min.z);
    world.extend(glm::dvec3(worldFromObject * glm::dvec4(p, 1.0)));
  }
  return world;
}

double largestCoordinate(const glm::dvec3& p) {
  const double m = std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  return std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
}

[[noreturn]] void tooFar(const Scene& scene, const std::string& what, double distance) {
  throw InputError(
      fmt::format("{}: {} lies {:g} from the camera; the renderers' float cannot square it (render-space "
                  "coordinates must stay within {:g}): move the camera nearer or scale the scene down",
                  scene.file.empty() ? "scene" : scene.file.string(), what, distance, kMaxRenderCoordinate));
}

}  // namespace

Scene eyeCentered(Scene scene) {
  const glm::dvec3 eye = scene.camera.position;
  scene.camera.position -= eye;
  scene.camera.target -= eye;
  for (Light& light : scene.lights)
    if (auto* point = std::get_if<PointLight>(&light)) point->position -= eye;
  for (Object& object : scene.objects) object.transform.translate -= eye;
  for (const Light& light : scene.lights)
    if (const auto* point = std::get_if<PointLight>(&light))
      if (const double d = largestCoordinate(point->position); !(d <= kMaxRenderCoordinate))
        tooFar(scene, "a point light", d);
  for (const Object& object : scene.objects) {
    const Bounds b = worldBounds(object);
    if (b.empty()) continue;
    if (const double d = std::max(largestCoordinate(b.min), largestCoordinate(b.max)); !(d <= kMaxRenderCoordinate))
      tooFar(scene, fmt::format("object \"{}\"", object.name), d);
  }
  return scene;
}

Scene sceneForFrame(Scene scene, int width, int height, std::optional<LightingModel> model) {
  scene = eyeCentered(std::move(scene));
  if (width > 0) scene.camera.width = width;
  if (height > 0) scene.camera.height = height;
  if (model) scene.lightingModel = *model;
  return scene;
}

void overrideVisibility(Scene& scene, std::optional<CullMode> cull, std::optional<bool> twoSided) {
  for (Object& object : scene.objects) {
    if (cull) object.visibility.cull = *cull;
    if (twoSided) object.visibility.twoSided = *twoSided;
  }
}

}  // namespace valo::scene
