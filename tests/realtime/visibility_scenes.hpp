#pragma once
// Scenes where the camera sees the inside of closed objects or objects cut by the clipping
// planes, for the visibility contract (scene/visibility.hpp): the exact reference, the ray-cast of
// each technique and every rasterizer must agree on what is visible under each cull mode.
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "scene/tessellation.hpp"

namespace valo::test {

struct VisibilityScene {
  std::string name;
  scene::Scene scene;
};

inline scene::Object visibilityObject(std::string name, scene::Shape shape, const glm::dvec3& kd) {
  scene::Object o;
  o.name = std::move(name);
  o.shape = std::move(shape);
  o.tessellation = scene::defaultTessellation(o.shape);
  o.material = {kd * 0.3, kd, glm::dvec3(0.4), 30};
  return o;
}

inline scene::Object visibilityMesh(std::string name, scene::Mesh mesh, const glm::dvec3& kd) {
  scene::MeshShape shape;
  shape.path = name;
  shape.mesh = std::make_shared<const scene::Mesh>(std::move(mesh));
  scene::Object o = visibilityObject(std::move(name), shape, kd);
  o.tessellation = std::monostate{};
  return o;
}

// Under one cull mode and two-sided setting for every object.
inline std::vector<VisibilityScene> visibilityScenes(scene::CullMode cull, bool twoSided) {
  scene::Scene base;
  base.camera.width = 160, base.camera.height = 120;
  base.camera.fovYDeg = 60;
  base.ambient = {0.1, 0.1, 0.1};
  // Directional lights from both sides, so that the back faces two-sided lighting flips are lit.
  base.lights = {scene::DirectionalLight{glm::normalize(glm::dvec3(-0.3, -0.5, -1)), {0.8, 0.8, 0.8}},
                 scene::DirectionalLight{glm::normalize(glm::dvec3(0.4, 0.2, 1)), {0.5, 0.5, 0.5}}};
  // Matte, so that its two large flat-shaded triangles, lit alike, do not differ along their diagonal.
  scene::Object wall = visibilityObject("wall", scene::Plane{{0, 0, -2}, {0, 0, 1}, {8, 8}}, {0.3, 0.6, 0.3});
  wall.material.ks = glm::dvec3(0);
  std::vector<VisibilityScene> scenes;

  // The held-out scene: a sphere opened by the near plane, its front surface 0.15 away.
  scene::Scene opened = base;
  opened.camera.position = {0, 0, 1.05}, opened.camera.near = 0.3;
  // A mesh ball crosses the near plane too, and the sphere's surface.
  opened.objects = {
      visibilityObject("sphere", scene::Sphere{{0, 0, 0}, 0.9}, {0.7, 0.3, 0.2}), wall,
      visibilityMesh("mesh-ball",
                     scene::tessellate(scene::Sphere{{0.35, 0.2, 0.75}, 0.15}, scene::IcosphereTessellation{3}),
                     {0.2, 0.5, 0.3})};
  scenes.push_back({"sphere-opened-by-near", opened});

  // Inside an analytic sphere, with a smaller one inside it.
  scene::Scene inside = base;
  inside.camera.position = {0.1, 0.05, 0.2};
  inside.objects = {visibilityObject("sphere", scene::Sphere{{0, 0, 0}, 1.5}, {0.7, 0.3, 0.2}),
                    visibilityObject("ball", scene::Sphere{{-0.2, 0, -0.8}, 0.3}, {0.2, 0.3, 0.8})};
  scenes.push_back({"inside-sphere", inside});

  // Inside a closed mesh (a room), a sphere in it.
  scene::Scene room = base;
  room.camera.position = {0.2, 0.1, 0.5};
  room.objects = {
      visibilityMesh("room", scene::tessellate(scene::Sphere{{0, 0, 0}, 2}, scene::IcosphereTessellation{3}),
                     {0.6, 0.6, 0.5}),
      visibilityObject("ball", scene::Sphere{{0.3, -0.2, -0.9}, 0.35}, {0.7, 0.3, 0.2})};
  scenes.push_back({"inside-closed-mesh", room});

  // A sphere and a torus cut by the far plane.
  scene::Scene cut = base;
  cut.camera.position = {0, 0.3, 3}, cut.camera.far = 3.1;
  cut.objects = {visibilityObject("sphere", scene::Sphere{{-0.5, 0, 0}, 0.8}, {0.7, 0.3, 0.2}),
                 visibilityObject("torus", scene::Torus{{0.8, 0, -0.1}, {0, 0, 1}, 0.6, 0.2}, {0.2, 0.3, 0.8}),
                 visibilityMesh("mesh-ball",
                                scene::tessellate(scene::Sphere{{0.1, -0.7, 0}, 0.4}, scene::IcosphereTessellation{3}),
                                {0.2, 0.5, 0.3})};
  scenes.push_back({"cut-by-far", cut});  // meshes and analytic shapes alike

  // An open mesh wound both ways: a grid whose alternate cells face away.
  scene::Mesh grid = scene::tessellate(scene::Plane{{0, 0, 0}, {0, 0, 1}, {2.4, 2.4}}, scene::PlaneTessellation{6});
  for (std::size_t t = 0; t < grid.triangles.size(); t += 2) std::swap(grid.triangles[t].y, grid.triangles[t].z);
  grid.closed = false;
  scene::Scene mixed = base;
  mixed.camera.position = {0.4, 0.6, 2.5};
  mixed.objects = {visibilityMesh("grid", grid, {0.6, 0.5, 0.3}), wall};
  scenes.push_back({"inconsistent-winding", mixed});

  for (VisibilityScene& v : scenes) {
    v.scene.camera.target = v.scene.camera.position + glm::dvec3(0, -0.05, -1);
    for (scene::Object& o : v.scene.objects) o.visibility = {cull, twoSided};
  }
  scenes[0].scene.camera.target = {0, 0, 0};
  return scenes;
}

}  // namespace valo::test
