#include "app/studies/vector_diagram.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "reference/reference.hpp"
#include "scene/image_draw.hpp"
#include "scene/image_io.hpp"

namespace valo::studies {
namespace {

glm::dvec3 towardsLight(const scene::Light& light, const glm::dvec3& p) {
  if (const auto* d = std::get_if<scene::DirectionalLight>(&light)) return glm::normalize(-d->direction);
  return glm::normalize(std::get<scene::PointLight>(light).position - p);
}

double degreesBetween(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180 / std::numbers::pi;
}

}  // namespace

LightingVectors lightingVectors(const scene::Scene& s) {
  if (s.lights.empty()) throw std::invalid_argument("the vector diagram needs a light");
  const reference::Reference ref(s, {});
  std::optional<LightingVectors> best;
  double bestScore = 2;
  for (int y = 0; y < s.camera.height; y += 2)
    for (int x = 0; x < s.camera.width; x += 2) {
      const auto hit = ref.probe(x + 0.5, y + 0.5);
      if (!hit || hit->object != 0) continue;
      LightingVectors v;
      v.x = x, v.y = y;
      v.position = hit->position;
      v.N = glm::normalize(hit->normal);
      v.L = towardsLight(s.lights[0], v.position);
      v.V = glm::normalize(s.camera.position - v.position);
      // Half turned away from the eye, so that N, and the vectors around it, show in the image.
      if (const double nv = glm::dot(v.N, v.V); nv < 0.35 || nv > 0.65) continue;
      const double score = std::abs(glm::dot(v.N, v.L) - std::cos(std::numbers::pi / 4));
      if (score >= bestScore) continue;
      v.R = 2 * glm::dot(v.N, v.L) * v.N - v.L;
      v.H = glm::normalize(v.L + v.V);
      v.angleRV = degreesBetween(v.R, v.V), v.angleNH = degreesBetween(v.N, v.H);
      best = v, bestScore = score;
    }
  if (!best) throw std::invalid_argument("the vector diagram needs object 0 facing the eye");
  return *best;
}

void drawLightingVectors(const scene::Scene& s, const LightingVectors& v, const std::filesystem::path& png) {
  scene::Image image = reference::renderReference(s, {}).image;
  for (float& value : image.pixels()) value = scene::srgbFromLinear(std::clamp(value, 0.0f, 1.0f));
  const glm::dmat4 clipFromWorld = s.camera.clipFromWorld();
  const auto pixelOf = [&](const glm::dvec3& p) {
    const glm::dvec4 c = clipFromWorld * glm::dvec4(p, 1.0);
    return glm::dvec2((c.x / c.w + 1) * 0.5 * s.camera.width, (1 - c.y / c.w) * 0.5 * s.camera.height);
  };
  const scene::Bounds b = scene::objectMesh(s.objects[0]).bounds();
  const double length = 0.18 * glm::length(b.max - b.min);  // about 0.6 of a sphere's radius
  const glm::dvec2 from = pixelOf(v.position);
  const std::pair<const char*, std::pair<glm::dvec3, scene::Rgb>> arrows[] = {{"N", {v.N, {1, 1, 1}}},
                                                                              {"L", {v.L, {1, 0.85f, 0.2f}}},
                                                                              {"V", {v.V, {0.3f, 0.9f, 1}}},
                                                                              {"R", {v.R, {1, 0.3f, 0.9f}}},
                                                                              {"H", {v.H, {0.4f, 1, 0.4f}}}};
  for (const auto& [name, arrow] : arrows) {
    const glm::dvec2 to = pixelOf(v.position + length * arrow.first);
    const int steps = int(std::ceil(glm::length(to - from))) + 1;
    for (int k = 0; k <= steps; ++k) {
      const glm::dvec2 p = from + (to - from) * (double(k) / steps);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = int(p.x) + dx, y = int(p.y) + dy;
          if (x < 0 || y < 0 || x >= image.width() || y >= image.height()) continue;
          for (int c = 0; c < 3; ++c) image.at(x, y, c) = arrow.second[std::size_t(c)];
        }
    }
    scene::drawText(image, std::clamp(int(to.x) + 4, 0, image.width() - 12),
                    std::clamp(int(to.y) - 8, 0, image.height() - 18), name, 16, arrow.second);
  }
  scene::writePng(image, png, scene::PngValues::Display);
}

nlohmann::json toJson(const LightingVectors& v) {
  const auto vec = [](const glm::dvec3& a) { return nlohmann::json::array({a.x, a.y, a.z}); };
  return {{"pixel", {v.x, v.y}},
          {"position", vec(v.position)},
          {"N", vec(v.N)},
          {"L", vec(v.L)},
          {"V", vec(v.V)},
          {"R", vec(v.R)},
          {"H", vec(v.H)},
          {"angle_R_V_deg", v.angleRV},
          {"angle_N_H_deg", v.angleNH}};
}

}  // namespace valo::studies
