#pragma once
// A valo scene: what a scene file (docs/scene-format.md) describes, validated.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/camera.hpp"
#include "scene/lighting.hpp"
#include "scene/shape.hpp"
#include "scene/technique.hpp"
#include "scene/tessellation.hpp"
#include "scene/transform.hpp"
#include "scene/variants.hpp"
#include "scene/visibility.hpp"

namespace valo::scene {

struct Object {
  std::string name;
  Shape shape;
  Transform transform;
  Material material;
  Tessellation tessellation;              // how the rasterizer draws an analytic shape
  Visibility visibility;                  // the scene file's `cull` and `two_sided`, the object's over the scene's
  Technique shading = kDefaultTechnique;  // the scene file's `shading` (scene/technique.hpp)
  VertexNormals vertexNormals = VertexNormals::Own;  // the scene's variants.vertex_normals
};

struct Scene {
  std::filesystem::path file;  // where it was read from ("" when built in code)
  Camera camera;
  LightingModel lightingModel = LightingModel::Phong;
  glm::dvec3 ambient{0, 0, 0};     // I_a
  glm::dvec3 background{0, 0, 0};  // colour where no surface is hit (A = 0)
  std::vector<Light> lights;
  std::vector<Object> objects;
  Variants variants;  // the thesis' literal definitions (scene/variants.hpp); objects hold vertexNormals
};

// The world-space triangles the rasterizer draws for one object: its shape tessellated (or its
// mesh as imported), transformed once in double and rounded to float. Both the rasterizer and the
// reference's flat/gouraud/phong surfaces use exactly this mesh. `segments` > 0 overrides the
// object's tessellation as `--tessellation N` does (tessellationForSegments).
Mesh objectMesh(const Object& object, int segments = 0);

// The number of triangles objectMesh(object, segments) makes, without making them.
long long objectTriangles(const Object& object, int segments = 0);

// The object's tessellation after the override.
Tessellation effectiveTessellation(const Object& object, int segments = 0);

// Every object's visibility overridden where an option is given (`--cull`, `--two-sided`).
void overrideVisibility(Scene& scene, std::optional<CullMode> cull, std::optional<bool> twoSided);

// The scene in render space: translated, in double, so that the camera sits at the origin (the
// world's axes are kept). Every renderer works there, so the float positions of the rasterizers
// and V = eye - P lose nothing when the scene is far from the world's origin: this is
// camera-relative rendering (docs/conventions.md, "Render space"), not luck.
Scene eyeCentered(Scene scene);

// The scene as a renderer draws it: in render space (eyeCentered), the camera resized to width x height (0 keeps the
// scene's; the field of view is kept) and the lighting model overridden when one is given.
Scene sceneForFrame(Scene scene, int width, int height, std::optional<LightingModel> model = std::nullopt);

}  // namespace valo::scene
