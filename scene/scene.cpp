#include "scene/scene.hpp"

#include <utility>

namespace valo::scene {

Tessellation effectiveTessellation(const Object& object, int segments) {
  return segments > 0 ? tessellationForSegments(object.shape, segments) : object.tessellation;
}

long long objectTriangles(const Object& object, int segments) {
  if (const auto* mesh = std::get_if<MeshShape>(&object.shape)) return static_cast<long long>(mesh->mesh->triangles.size());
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
                if constexpr (requires { tessellate(centered, tess); }) return tessellate(centered, tess);
                else return Mesh{};  // the parser only pairs a shape with its own tessellations
              },
              t);
        }
      },
      object.shape);

  const glm::dmat4 worldFromObject = object.transform.worldFromObject();
  const glm::dmat3 normalFromObject = object.transform.normalWorldFromObject();
  for (glm::vec3& p : mesh.positions) p = glm::vec3(worldFromObject * glm::dvec4(glm::dvec3(p) + center, 1.0));
  for (glm::vec3& n : mesh.normals) n = glm::vec3(glm::normalize(normalFromObject * glm::dvec3(n)));
  return mesh;
}

Scene eyeCentered(Scene scene) {
  const glm::dvec3 eye = scene.camera.position;
  scene.camera.position -= eye;
  scene.camera.target -= eye;
  for (Light& light : scene.lights)
    if (auto* point = std::get_if<PointLight>(&light)) point->position -= eye;
  for (Object& object : scene.objects) object.transform.translate -= eye;
  return scene;
}

Scene sceneForFrame(Scene scene, int width, int height, std::optional<LightingModel> model) {
  scene = eyeCentered(std::move(scene));
  if (width > 0) scene.camera.width = width;
  if (height > 0) scene.camera.height = height;
  if (model) scene.lightingModel = *model;
  return scene;
}

const char* lightingModelName(LightingModel model) {
  return model == LightingModel::Phong ? "phong" : "blinn-phong";
}

const char* cullModeName(CullMode mode) {
  return mode == CullMode::Back ? "back" : mode == CullMode::Front ? "front" : "none";
}

void overrideVisibility(Scene& scene, std::optional<CullMode> cull, std::optional<bool> twoSided) {
  for (Object& object : scene.objects) {
    if (cull) object.visibility.cull = *cull;
    if (twoSided) object.visibility.twoSided = *twoSided;
  }
}

}  // namespace valo::scene
