#pragma once
// The benchmarks' scene: 1920x1080, one light, Blinn-Phong, a UV sphere of `segments` x
// segments/2 (2 s (s/2 - 1) triangles) at `distance` from the camera. The light is directional (L
// and I constant over the frame) or a point light (L and the attenuation per shaded point).

#include "scene/scene.hpp"

namespace valo::bench {

enum class BenchLight { Directional, Point };

inline scene::Scene sphereScene(int segments, double distance, BenchLight light = BenchLight::Directional) {
  scene::Scene s;
  s.camera.position = {0, 0, distance};
  s.camera.fovYDeg = 30;
  s.camera.width = 1920;
  s.camera.height = 1080;
  s.lightingModel = scene::LightingModel::BlinnPhong;
  s.ambient = {0.05, 0.05, 0.05};
  if (light == BenchLight::Directional)
    s.lights = {scene::DirectionalLight{glm::normalize(glm::dvec3(-1, -1, -2)), {1, 1, 1}}};
  else  // on the same side as the directional light, near enough that L varies across the sphere
    s.lights = {scene::PointLight{{1.5, 1.5, 3}, {1.4, 1.4, 1.4}, {1, 0.05, 0.02}}};
  scene::Object o;
  o.name = "sphere";
  o.shape = scene::Sphere{{0, 0, 0}, 1};
  o.material = {{0.6, 0.3, 0.2}, {0.6, 0.3, 0.2}, {0.5, 0.5, 0.5}, 60};
  o.tessellation = scene::UvSphereTessellation{segments, segments / 2};
  s.objects = {o};
  return s;
}

}  // namespace valo::bench
