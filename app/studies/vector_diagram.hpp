#pragma once
// The thesis' diagram of the lighting vectors at a surface point (N, L, V, R, H), drawn from the
// reference's probe of the actual scene rather than by hand: at one pixel of the first light's
// lit side, every vector in double as the reference evaluates them, projected onto the exact
// image and labelled.
#include <filesystem>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/scene.hpp"

namespace valo::studies {

struct LightingVectors {
  int x = 0, y = 0;  // the pixel probed
  glm::dvec3 position{0};
  glm::dvec3 N{0}, L{0}, V{0}, R{0}, H{0};  // unit; R = 2 (N.L) N - L, H = (L + V) / |L + V|
  double angleRV = 0, angleNH = 0;          // degrees: Phong's and Blinn's specular angles
};

// The vectors at the pixel of object 0 whose N.L is nearest cos 45° among those half turned from
// the eye (N.V in [0.35, 0.65], so that N shows in the image), for the scene's first light.
// Throws std::invalid_argument where the scene has no light or no such pixel.
LightingVectors lightingVectors(const scene::Scene& s);

// The exact image with the vectors drawn from the probed point, written as a display PNG.
void drawLightingVectors(const scene::Scene& s, const LightingVectors& v, const std::filesystem::path& png);

nlohmann::json toJson(const LightingVectors& v);

}  // namespace valo::studies
