#pragma once
// The lighting equations of scene/lighting.hpp for kLanes pixels at once, specialized by the same
// LightingKernel (scene/lighting_kernel.hpp): the rasterizer's Phong per-pixel stage. Each lane
// computes what LightingKernel::shade<float> computes for its pixel, operation for operation;
// where the scalar code branches, the lanes compute both sides and keep one by a mask, and a term
// no lane needs is skipped.

#include <glm/glm.hpp>

#include "realtime/lanes.hpp"
#include "scene/lighting_kernel.hpp"

namespace valo::realtime {

inline Vec3x splat(const glm::vec3& v) { return {F32x{} + v.x, F32x{} + v.y, F32x{} + v.z}; }
inline Vec3x operator*(const Vec3x& a, const glm::vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }

struct TermsX {
  Vec3x ambient{}, diffuse{}, specular{};
};

inline TermsX select(I32x mask, const TermsX& a, const TermsX& b) {
  return {select(mask, a.ambient, b.ambient), select(mask, a.diffuse, b.diffuse), select(mask, a.specular, b.specular)};
}

// A material for the lanes. Below smallestBase = 2^(-126/n) the power base^n is not a normal
// float; libmvec's powf then takes its scalar path for the whole vector (a third of a sphere's
// pixels at n = 60), so such a term is taken as 0 instead of the subnormal powf would return: a
// difference below 1.2e-38.
struct LaneMaterial {
  scene::MaterialT<float> material;
  float smallestBase;
  explicit LaneMaterial(const scene::MaterialT<float>& m) : material(m), smallestBase(std::exp2(-126.0f / m.shininess)) {}
};

struct LightSampleX {
  Vec3x toLight, intensity;
};

inline LightSampleX sampleLight(const scene::LightSample<float>& directional) {
  return {splat(directional.toLight), splat(directional.intensity)};
}

// scene::sampleLight for a point light: no light where the light is at the shaded point.
inline LightSampleX sampleLight(const scene::PointLightT<float>& light, const Vec3x& P) {
  const Vec3x d = splat(light.position) - P;
  const F32x distance = sqrtLanes(dot(d, d));
  const I32x away = distance > 0.0f;
  const glm::vec3& a = light.attenuation;
  const F32x factor = 1.0f / (a.x + a.y * distance + a.z * distance * distance);
  const Vec3x none{};
  return {select(away, d / distance, none), select(away, splat(light.intensity) * factor, none)};
}

// scene::addLight: I_v [k_d max(0, N.L) + k_s max(0, base)^n], base = V.R or N.H.
template <scene::LightingModel M, bool Specular>
void addLight(TermsX& terms, const LaneMaterial& lane, const Vec3x& N, const Vec3x& V, const LightSampleX& light) {
  const scene::MaterialT<float>& material = lane.material;
  const F32x NdotL = dot(N, light.toLight);
  const I32x lit = NdotL > 0.0f;  // false on the unlit side and for NaN
  if (!anyLane(lit)) return;
  terms.diffuse = select(lit, terms.diffuse + light.intensity * material.kd * NdotL, terms.diffuse);
  if constexpr (Specular) {
    F32x base;
    if constexpr (M == scene::LightingModel::Phong) {
      const Vec3x R = N * (2.0f * NdotL) - light.toLight;
      base = dot(V, R);
    } else {
      const Vec3x sum = light.toLight + V;
      const F32x length = sqrtLanes(dot(sum, sum));
      base = length > 0.0f ? dot(N, sum) / length : F32x{};  // L = -V: no specular
    }
    const I32x shiny = lit & (base >= lane.smallestBase);
    if (!anyLane(shiny)) return;
    const F32x power = powLanes(shiny ? base : F32x{} + 1.0f, material.shininess);
    terms.specular = select(shiny, terms.specular + light.intensity * material.ks * power, terms.specular);
  }
}

// LightingKernel::shade for kLanes points of one material.
template <typename Kernel>
TermsX shadeLanes(const scene::PreparedLights<float>& lights, const LaneMaterial& material, const Vec3x& P,
                  const Vec3x& N, const Vec3x& V) {
  constexpr scene::LightingModel M = Kernel::model;
  constexpr bool S = Kernel::specular;
  TermsX terms;
  if constexpr (Kernel::ambient) terms.ambient = splat(material.material.ka * lights.ambient);
  if constexpr (Kernel::lightSet == scene::LightSet::SingleDirectional) {
    addLight<M, S>(terms, material, N, V, sampleLight(lights.directional[0]));
  } else {
    for (const scene::LightSample<float>& d : lights.directional) addLight<M, S>(terms, material, N, V, sampleLight(d));
    if constexpr (Kernel::lightSet == scene::LightSet::Mixed)
      for (const scene::PointLightT<float>& p : lights.point) addLight<M, S>(terms, material, N, V, sampleLight(p, P));
  }
  return terms;
}

}  // namespace valo::realtime
