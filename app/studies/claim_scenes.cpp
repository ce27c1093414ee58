#include "app/studies/claim_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <variant>

#include <fmt/format.h>

#include "scene/tessellation.hpp"

namespace valo::studies {

bool isSpecular(const scene::Material& m) { return m.ks != glm::dvec3(0); }

double rotationTurnDeg(const scene::Object& object) {
  if (!std::holds_alternative<scene::MeshShape>(object.shape))
    if (const auto* uv = std::get_if<scene::UvSphereTessellation>(&object.tessellation)) return 360.0 / uv->segments;
  const scene::Mesh mesh = scene::objectMesh(object);
  const scene::Bounds b = mesh.bounds();
  const glm::dvec3 centre = 0.5 * (b.min + b.max);
  double edges = 0, radius = 0;
  std::size_t n = 0;
  for (const glm::uvec3& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = mesh.positions[t[k]], q = mesh.positions[t[(k + 1) % 3]];
      edges += glm::length(q - p), ++n;
      radius = std::max(radius, glm::length(p - centre));
    }
  return n && radius > 0 ? edges / double(n) / radius * 180 / std::numbers::pi : 0;
}

scene::Scene sideBySide(const scene::Scene& s, int copies, const std::function<void(scene::Object&, int)>& adjust) {
  const glm::dvec3 right = s.camera.frame().right;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const scene::Object& o : s.objects) {
    const scene::Bounds b = scene::objectMesh(o).bounds();
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 p{corner & 1 ? b.max.x : b.min.x, corner & 2 ? b.max.y : b.min.y,
                         corner & 4 ? b.max.z : b.min.z};
      lo = std::min(lo, glm::dot(p, right)), hi = std::max(hi, glm::dot(p, right));
    }
  }
  const double spacing = 1.2 * (hi - lo);
  scene::Scene out = s;
  out.camera.width *= copies;
  out.objects.clear();
  for (int k = 0; k < copies; ++k)
    for (scene::Object o : s.objects) {
      o.name += fmt::format("-{}", k);
      o.transform.translate += (k - 0.5 * (copies - 1)) * spacing * right;
      adjust(o, k);
      out.objects.push_back(std::move(o));
    }
  return out;
}

ClaimScenes deriveClaimScenes(const scene::Scene& scene) {
  ClaimScenes c;
  c.specular = scene;
  const auto specularObjects = std::count_if(scene.objects.begin(), scene.objects.end(),
                                             [](const scene::Object& o) { return isSpecular(o.material); });
  if (specularObjects == 0) {
    for (scene::Object& o : c.specular.objects) o.material.ks = glm::dvec3(0.5), o.material.shininess = 30;
    c.derivation["specular"] = "the scene has no specular object: each was given k_s = 0.5, n = 30";
  } else {
    c.derivation["specular"] = "the scene";
  }
  c.matte = c.specular;
  for (scene::Object& o : c.matte.objects) o.material.ks = glm::dvec3(0);
  c.derivation["matte"] = "the specular scene with every k_s = 0";

  const bool ownShading = std::any_of(scene.objects.begin(), scene.objects.end(), [&](const scene::Object& o) {
    return o.shading != scene.objects.front().shading;
  });
  if (ownShading) {
    c.hybrid = scene;
    c.derivation["hybrid"] = "the scene with its objects' own \"shading\"";
  } else if (specularObjects > 0 && std::size_t(specularObjects) < scene.objects.size()) {
    c.hybrid = scene;
    for (scene::Object& o : c.hybrid.objects)
      o.shading = isSpecular(o.material) ? scene::Technique::Phong : scene::Technique::Gouraud;
    c.derivation["hybrid"] = "the scene, its matte objects Gouraud and its specular ones Phong";
  } else {
    c.hybrid = sideBySide(c.specular, 2, [](scene::Object& o, int k) {
      o.shading = k == 0 ? scene::Technique::Phong : scene::Technique::Gouraud;
      if (k == 1) o.material.ks = glm::dvec3(0);
    });
    c.derivation["hybrid"] =
        "the specular scene's objects (Phong) beside their matte twins (Gouraud, k_s = 0), the camera twice as wide";
  }
  return c;
}

}  // namespace valo::studies
