#pragma once
// How many arithmetic operations one evaluation of the lighting equation costs (docs/figures.md,
// "Operation counts"): scene::LightingKernel::shade — the reference's scalar kernel, which the
// rasterizer's lanes (scene/lighting_lanes.hpp) follow operation for operation — run on a number
// type that counts what is done to it. The thesis argues its cost claims from such counts.
#include <nlohmann/json.hpp>

#include "scene/lighting.hpp"
#include "scene/scene.hpp"

namespace valo::studies {

struct OperationCount {
  long add = 0, mul = 0, div = 0, sqrt = 0, pow = 0, compare = 0;  // add counts subtractions

  long arithmetic() const { return add + mul + div + sqrt + pow; }
};

struct CountedEvaluation {
  OperationCount operations;
  glm::dvec3 colour{0};  // what the evaluation computed: the equation's value, in double
};

// The operations of one evaluation at P (unit normal N, unit V towards the eye) under the scene's
// lights and ambient, with its ambient and specular terms on.
CountedEvaluation countLighting(scene::LightingModel model, const scene::Scene& lights, const scene::Material& material,
                                const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& V);

enum class LightKind { Directional, Point };

// One light of that kind at a lit point of the thesis' sphere's material with its highlight on,
// so that every branch of the equation is taken.
CountedEvaluation countLighting(scene::LightingModel model, LightKind light);

nlohmann::json toJson(const OperationCount& c);

}  // namespace valo::studies
