#pragma once
// `valo export`: a scene as an external renderer loads it (docs/external-renderers.md). Writes
// DIR/scene.gltf and DIR/scene.bin (glTF 2.0 through tinygltf, the only code that includes it) and
// DIR/camera.json. Every object is one mesh holding exactly the triangles valo's rasterizers draw
// (scene::objectMesh: tessellated, welded, with its vertex normals) under an identity node, in
// valo's render space: the world translated so that the camera sits at the origin
// (docs/conventions.md, "Render space"), so the float positions are bit for bit the rasterizer's
// and lose nothing far from the world's origin; `extras.valo.origin` of the scene and camera.json's
// `origin` give the world position of the render-space origin. The camera is a perspective camera node, the lights
// KHR_lights_punctual nodes, and everything glTF cannot say (valo's Phong coefficients, attenuation, the lighting
// model, ambient, background, visibility) is kept under `extras.valo`.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace valo::exporter {

struct ExportOptions {
  int segments = 0;                              // as --tessellation: 0 keeps each object's own
  int width = 0, height = 0;                     // 0 keeps the camera's
  std::optional<scene::LightingModel> lighting;  // over the scene's
};

struct ExportedFiles {
  std::filesystem::path gltf, bin, camera;
};

// Writes the three files of the world-space `scene` into `dir` (created when missing), each
// atomically; returns their paths.
ExportedFiles exportScene(const scene::Scene& scene, const std::filesystem::path& dir,
                          const ExportOptions& options = {});

// camera.json of a render-space camera whose origin is at `origin` in the world: size, the
// camera's parameters, its view, projection and clip-from-world matrices (column-major doubles, as
// glUniformMatrix4dv takes them) and the image conventions.
nlohmann::json cameraJson(const scene::Camera& camera, const glm::dvec3& origin);

}  // namespace valo::exporter
