#include "app/studies/operation_count.hpp"

#include <cmath>
#include <limits>

#include "scene/lighting_kernel.hpp"

namespace valo::studies {
namespace {

OperationCount counted;  // what Counted has done since the last reset (one thread: a study)

// A double that counts each arithmetic operation and comparison done with it. Construction and
// copies are free: they are register moves, not arithmetic.
struct Counted {
  double v = 0;
  constexpr Counted() = default;
  constexpr Counted(double x) : v(x) {}  // NOLINT: implicit, as a literal converts to double

  friend Counted operator+(Counted a, Counted b) { return ++counted.add, Counted(a.v + b.v); }
  friend Counted operator-(Counted a, Counted b) { return ++counted.add, Counted(a.v - b.v); }
  friend Counted operator*(Counted a, Counted b) { return ++counted.mul, Counted(a.v * b.v); }
  friend Counted operator/(Counted a, Counted b) { return ++counted.div, Counted(a.v / b.v); }
  friend Counted operator-(Counted a) { return Counted(-a.v); }  // a sign flip, not arithmetic
  Counted& operator+=(Counted b) { return *this = *this + b; }
  Counted& operator-=(Counted b) { return *this = *this - b; }
  Counted& operator*=(Counted b) { return *this = *this * b; }
  Counted& operator/=(Counted b) { return *this = *this / b; }
  friend bool operator>(Counted a, Counted b) { return ++counted.compare, a.v > b.v; }
  friend bool operator<(Counted a, Counted b) { return ++counted.compare, a.v < b.v; }
  friend bool operator>=(Counted a, Counted b) { return ++counted.compare, a.v >= b.v; }
  friend bool operator<=(Counted a, Counted b) { return ++counted.compare, a.v <= b.v; }
  friend bool operator==(Counted a, Counted b) { return ++counted.compare, a.v == b.v; }
  // Found by argument-dependent lookup from glm's length and inversesqrt and scene::addLight.
  friend Counted sqrt(Counted a) { return ++counted.sqrt, Counted(std::sqrt(a.v)); }
  friend Counted pow(Counted a, Counted b) { return ++counted.pow, Counted(std::pow(a.v, b.v)); }
};

}  // namespace
}  // namespace valo::studies

// glm's geometric functions accept IEEE 754 types only; Counted is a double that counts.
template <>
struct std::numeric_limits<valo::studies::Counted> : std::numeric_limits<double> {};

namespace valo::studies {

CountedEvaluation countLighting(scene::LightingModel model, const scene::Scene& s, const scene::Material& m,
                                const glm::dvec3& P, const glm::dvec3& N, const glm::dvec3& V) {
  const auto lights = scene::PreparedLights<Counted>::of(s);  // per frame: not counted
  const scene::MaterialT<Counted> material = m.cast<Counted>();
  const scene::Vec3<Counted> p(P), n(N), v(V);
  counted = {};
  // The general kernel: one loop over the directional lights, one over the point lights.
  using scene::LightingKernel, scene::LightingModel, scene::LightSet;
  const scene::LightingTerms<Counted> terms =
      model == LightingModel::Phong
          ? LightingKernel<LightingModel::Phong, true, true, LightSet::Mixed>::shade(lights, material, p, n, v)
          : LightingKernel<LightingModel::BlinnPhong, true, true, LightSet::Mixed>::shade(lights, material, p, n, v);
  CountedEvaluation result{.operations = counted, .colour = glm::dvec3(0)};
  const scene::Vec3<Counted> total = terms.total();
  result.colour = {total.x.v, total.y.v, total.z.v};
  return result;
}

CountedEvaluation countLighting(scene::LightingModel model, LightKind kind) {
  scene::Scene s;
  s.ambient = glm::dvec3(0.1);
  const glm::dvec3 P{0, 0, 1}, eye{0, 0, 4};
  if (kind == LightKind::Directional)
    s.lights.push_back(scene::DirectionalLight{glm::dvec3(-0.2, -0.1, -1), glm::dvec3(1)});
  else
    s.lights.push_back(scene::PointLight{glm::dvec3(0.8, 0.4, 4), glm::dvec3(1), glm::dvec3(1, 0.05, 0.01)});
  scene::Material m;
  m.ks = glm::dvec3(0.5), m.shininess = 30;
  return countLighting(model, s, m, P, glm::dvec3(0, 0, 1), glm::normalize(eye - P));
}

nlohmann::json toJson(const OperationCount& c) {
  return {{"add", c.add},
          {"mul", c.mul},
          {"div", c.div},
          {"sqrt", c.sqrt},
          {"pow", c.pow},
          {"compare", c.compare},
          {"arithmetic", c.arithmetic()}};
}

}  // namespace valo::studies
