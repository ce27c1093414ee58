#include "scene/lighting_kernel.hpp"

#include <algorithm>

namespace valo::scene {

LightingFeatures LightingFeatures::of(const Scene& scene, LightingModel model) {
  LightingFeatures f;
  f.model = model;
  f.specular = std::any_of(scene.objects.begin(), scene.objects.end(),
                           [](const Object& o) { return o.material.ks != glm::dvec3(0); });
  f.ambient = scene.ambient != glm::dvec3(0);
  const bool allDirectional = std::all_of(scene.lights.begin(), scene.lights.end(),
                                          [](const Light& l) { return std::holds_alternative<DirectionalLight>(l); });
  f.lights = !allDirectional            ? LightSet::Mixed
             : scene.lights.size() == 1 ? LightSet::SingleDirectional
                                        : LightSet::Directional;
  return f;
}

std::vector<std::string> LightingFeatures::explain() const {
  std::vector<std::string> lines;
  lines.push_back(std::string("lighting model: ") + lightingModelName(model));
  if (!specular) lines.push_back("no specular term: every k_s is 0");
  if (!ambient) lines.push_back("no ambient term: I_a is 0");
  if (lights == LightSet::SingleDirectional)
    lines.push_back("single directional light: L and I constant, one evaluation per point");
  else if (lights == LightSet::Directional)
    lines.push_back("all lights directional: L computed once per light, not per point");
  else
    lines.push_back("point lights present: L and attenuation per shaded point");
  return lines;
}

}  // namespace valo::scene
