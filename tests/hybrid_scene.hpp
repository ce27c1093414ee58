#pragma once
// The scene the hybrid's tests draw: data/scenes/thesis-hybrid.json's matte (gouraud) and
// specular (phong) spheres before a flat-shaded plane that crosses both silhouettes, so that all
// three techniques meet in one frame.
#include <filesystem>

#include "scene/scene_file.hpp"
#include "scene/tessellation.hpp"

namespace valo::test {

inline scene::Scene hybridScene() {
  scene::Scene s = scene::loadScene(std::filesystem::path(VALO_DATA_DIR) / "scenes" / "thesis-hybrid.json");
  scene::Object wall;
  wall.name = "wall";
  wall.shape = scene::Plane{{0, 0, -1.5}, {0, 0, 1}, {9, 5}};
  wall.tessellation = scene::defaultTessellation(wall.shape);
  wall.material.kd = wall.material.ka = {0.5, 0.5, 0.45};
  wall.material.ks = {0.2, 0.2, 0.2};
  wall.material.shininess = 8;
  wall.shading = scene::Technique::Flat;
  s.objects.push_back(wall);
  return s;
}

}  // namespace valo::test
