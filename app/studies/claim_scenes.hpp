#pragma once
// The scenes `valo figures` measures the thesis' claims on (docs/figures.md, "Claims on any
// scene"): a specular scene, its matte twin, a hybrid (matte objects Gouraud, specular ones
// Phong) and the turn under which the highlight claim rotates an object. From data/ they are the
// thesis' spheres; from a user's scene (`--scene FILE`) they are derived, and `derivation` says how.
#include <functional>

#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace valo::studies {

struct ClaimScenes {
  scene::Scene specular, matte, hybrid;
  nlohmann::json derivation;
};

bool isSpecular(const scene::Material& m);

// A turn after which the object's pattern of triangles has moved by about one triangle: for a UV
// sphere one segment (360° / segments), its vertices' pattern repeating; otherwise the angle the
// mesh's mean edge subtends at its bounding radius, about the object's own y axis.
double rotationTurnDeg(const scene::Object& object);

// The claims' scenes derived from any scene:
//   - specular: the scene, or, when no object has k_s, every object given k_s = 0.5, n = 30;
//   - matte: the specular scene with every k_s = 0;
//   - hybrid: the scene itself when its objects' "shading" keys differ; else each object Gouraud
//     when matte and Phong when specular, when it has both kinds; else the specular scene's
//     objects (Phong) beside their matte twins (Gouraud), side by side (sideBySide).
ClaimScenes deriveClaimScenes(const scene::Scene& scene);

// `copies` of the scene's objects side by side along the camera's right axis, a fifth of their
// width apart, each copy k adjusted by `adjust(object, k)`; the camera `copies` times as wide
// with its vertical field of view kept.
scene::Scene sideBySide(const scene::Scene& s, int copies, const std::function<void(scene::Object&, int)>& adjust);

}  // namespace valo::studies
