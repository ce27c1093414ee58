#pragma once
// The lighting equations of docs/design.md, in one header templated over the number type: instantiated
// with double by the reference and with float by the software rasterizer. The GLSL in
// realtime/gl/ mirrors these functions line by line.
//
//   Phong (1975):        I = k_a I_a + sum_v I_v [ k_d max(0, N.L_v) + k_s max(0, V.R_v)^n ]
//   Blinn-Phong (1977):  I = k_a I_a + sum_v I_v [ k_d max(0, N.L_v) + k_s max(0, N.H_v)^n ]
//
// with R_v = 2(L_v.N)N - L_v and H_v = (L_v + V) / |L_v + V|. A light contributes nothing where
// N.L_v <= 0, and no specular where L_v = -V (H undefined).

#include <cmath>
#include <span>
#include <variant>

#include <glm/glm.hpp>

#include "scene/enum_names.hpp"
#include "scene/light.hpp"
#include "scene/material.hpp"

namespace valo::scene {

enum class LightingModel { Phong, BlinnPhong };
inline constexpr EnumNames<LightingModel, 2> kLightingModelNames{
    {{LightingModel::Phong, "phong"}, {LightingModel::BlinnPhong, "blinn-phong"}}};
inline const char* lightingModelName(LightingModel model) { return nameOf(kLightingModelNames, model); }

// The three terms of the equation, kept apart for the AOVs and for tests of each term.
template <typename T>
struct LightingTerms {
  Vec3<T> ambient{0};
  Vec3<T> diffuse{0};
  Vec3<T> specular{0};

  Vec3<T> total() const { return ambient + diffuse + specular; }
};

// What one light delivers at a surface point: the unit vector towards it and its intensity
// after attenuation.
template <typename T>
struct LightSample {
  Vec3<T> toLight;
  Vec3<T> intensity;
};

template <typename T>
LightSample<T> sampleLight(const DirectionalLightT<T>& light, const Vec3<T>& /*position*/) {
  return {-glm::normalize(light.direction), light.intensity};
}

template <typename T>
LightSample<T> sampleLight(const PointLightT<T>& light, const Vec3<T>& position) {
  const Vec3<T> d = light.position - position;
  const T distance = glm::length(d);
  // A light at the shaded point has no direction (N.L has no limit there): it adds nothing,
  // rather than the NaN of 0 / 0 (valo stress, point-light-on-surface).
  if (!(distance > T(0))) return {Vec3<T>(0), Vec3<T>(0)};
  const Vec3<T>& a = light.attenuation;
  const T factor = T(1) / (a.x + a.y * distance + a.z * distance * distance);
  return {d / distance, light.intensity * factor};
}

// The specular base: V.R (Phong) or N.H (Blinn-Phong), before the max(0, .) and the exponent.
// NdotL is passed in because the caller has it already.
template <LightingModel M, typename T>
T specularBase(const Vec3<T>& N, const Vec3<T>& L, const Vec3<T>& V, T NdotL) {
  if constexpr (M == LightingModel::Phong) {
    const Vec3<T> R = T(2) * NdotL * N - L;
    return glm::dot(V, R);
  } else {
    const Vec3<T> sum = L + V;
    const T length = glm::length(sum);
    if (!(length > T(0))) return T(0);  // L = -V: H is undefined, the light adds no specular
    return glm::dot(N, sum) / length;
  }
}

// Adds one light's I_v [k_d max(0, N.L) + k_s max(0, base)^n] to `terms`. N, L and V are unit
// vectors; `Specular` is false when the scene's k_s is zero everywhere, so no specular work is done.
template <LightingModel M, bool Specular = true, typename T>
void addLight(LightingTerms<T>& terms, const MaterialT<T>& material, const Vec3<T>& N, const Vec3<T>& V,
              const LightSample<T>& light) {
  const T NdotL = glm::dot(N, light.toLight);
  if (!(NdotL > T(0))) return;  // unlit side (and NaN): neither diffuse nor specular
  terms.diffuse += light.intensity * material.kd * NdotL;
  if constexpr (Specular) {
    const T base = specularBase<M>(N, light.toLight, V, NdotL);
    using std::pow;  // and a counting number type's own (app/studies/operation_count.hpp)
    if (base > T(0)) terms.specular += light.intensity * material.ks * pow(base, material.shininess);
  }
}

// The whole equation at a surface point P with unit normal N and unit view vector V (towards the
// eye), over every light of the scene.
template <LightingModel M, bool Specular = true, typename T>
LightingTerms<T> evaluateLighting(const MaterialT<T>& material, const Vec3<T>& ambient,
                                  std::span<const LightT<T>> lights, const Vec3<T>& P, const Vec3<T>& N,
                                  const Vec3<T>& V) {
  LightingTerms<T> terms;
  terms.ambient = material.ka * ambient;
  for (const LightT<T>& light : lights)
    std::visit([&](const auto& l) { addLight<M, Specular>(terms, material, N, V, sampleLight(l, P)); }, light);
  return terms;
}

// Runtime choice of the model, resolved once (not per pixel) by the callers' dispatch.
template <typename T>
LightingTerms<T> evaluateLighting(LightingModel model, const MaterialT<T>& material, const Vec3<T>& ambient,
                                  std::span<const LightT<T>> lights, const Vec3<T>& P, const Vec3<T>& N,
                                  const Vec3<T>& V) {
  return model == LightingModel::Phong
             ? evaluateLighting<LightingModel::Phong>(material, ambient, lights, P, N, V)
             : evaluateLighting<LightingModel::BlinnPhong>(material, ambient, lights, P, N, V);
}

}  // namespace valo::scene
