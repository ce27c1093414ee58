#pragma once
// The lighting equations of scene/lighting.hpp for W points at once (kLanes, or 16 floats),
// specialized by the same LightingKernel (scene/lighting_kernel.hpp): the rasterizer's Phong
// per-pixel stage in float, the reference's shading in double. Each lane computes what
// LightingKernel::shade<T> computes for its point, operation for operation; where the scalar code
// branches, the lanes compute both sides and keep one by a mask, and a term no lane needs is
// skipped.

#include <cmath>
#include <limits>

#include <glm/glm.hpp>

#include "scene/lanes.hpp"
#include "scene/lighting_kernel.hpp"

namespace valo::scene {

template <typename T, int W = kLanes>
struct TermsL {
  Vec3L<T, W> ambient{}, diffuse{}, specular{};
};

template <typename T, int W>
TermsL<T, W> select(LaneMask<T, W> mask, const TermsL<T, W>& a, const TermsL<T, W>& b) {
  return {select<T>(mask, a.ambient, b.ambient), select<T>(mask, a.diffuse, b.diffuse),
          select<T>(mask, a.specular, b.specular)};
}

// A material for the lanes. Below smallestBase = 2^(min_exponent/n) the power base^n is not a
// normal number (nor twice the smallest); such a term is taken as 0 instead of the subnormal
// scene::addLight's pow would return: a difference below 2.4e-38 in float, 4.5e-308 in double
// (docs/realtime.md). Subnormals cost a microcode assist per operation in float, and are outside
// the double powLanes' range.
template <typename T>
struct LaneMaterial {
  MaterialT<T> material;
  T smallestBase;
  explicit LaneMaterial(const MaterialT<T>& m)
      : material(m), smallestBase(std::exp2(T(std::numeric_limits<T>::min_exponent) / m.shininess)) {}
};

template <typename T, int W>
struct LightSampleL {
  Vec3L<T, W> toLight, intensity;
};

template <int W, typename T>
LightSampleL<T, W> sampleLight(const LightSample<T>& directional) {
  return {splat<T, W>(directional.toLight), splat<T, W>(directional.intensity)};
}

// scene::sampleLight for a point light: no light where the light is at the shaded point.
template <typename T, int W>
LightSampleL<T, W> sampleLight(const PointLightT<T>& light, const Vec3L<T, W>& P) {
  const Vec3L<T, W> d = splat<T, W>(light.position) - P;
  const Lanes<T, W> distance = sqrtLanes(dot(d, d));
  const LaneMask<T, W> away = greater(distance, T(0));
  const Vec3<T>& a = light.attenuation;
  const Lanes<T, W> factor = T(1) / (a.x + a.y * distance + a.z * distance * distance);
  const Vec3L<T, W> none{};
  return {select<T, W>(away, d / distance, none), select<T, W>(away, splat<T, W>(light.intensity) * factor, none)};
}

// scene::addLight: I_v [k_d max(0, N.L) + k_s max(0, base)^n], base = V.R or N.H.
template <LightingModel M, bool Specular, typename T, int W>
[[gnu::always_inline]] inline void addLight(TermsL<T, W>& terms, const LaneMaterial<T>& lane, const Vec3L<T, W>& N,
                                            const Vec3L<T, W>& V, const LightSampleL<T, W>& light) {
  const MaterialT<T>& material = lane.material;
  const Lanes<T, W> NdotL = dot(N, light.toLight);
  const LaneMask<T, W> lit = greater(NdotL, T(0));  // false on the unlit side and for NaN
  if (!anyLane(lit)) return;
  terms.diffuse = select<T, W>(lit, terms.diffuse + light.intensity * material.kd * NdotL, terms.diffuse);
  if constexpr (Specular) {
    Lanes<T, W> base;
    if constexpr (M == LightingModel::Phong) {
      const Vec3L<T, W> R = N * (T(2) * NdotL) - light.toLight;
      base = dot(V, R);
    } else {
      const Vec3L<T, W> sum = light.toLight + V;
      const Lanes<T, W> length = sqrtLanes(dot(sum, sum));
      base = choose(greater(length, T(0)), dot(N, sum) / length, Lanes<T, W>{});  // L = -V: no specular
    }
    const LaneMask<T, W> shiny = lit & greaterEqual(base, lane.smallestBase);
    if (!anyLane(shiny)) return;
    const Lanes<T, W> power = powLanes(choose(shiny, base, Lanes<T, W>{} + T(1)), material.shininess);
    terms.specular = select<T, W>(shiny, terms.specular + light.intensity * material.ks * power, terms.specular);
  }
}

// LightingKernel::shade for W points of one material.
template <typename Kernel, typename T, int W>
TermsL<T, W> shadeLanes(const PreparedLights<T>& lights, const LaneMaterial<T>& material, const Vec3L<T, W>& P,
                        const Vec3L<T, W>& N, const Vec3L<T, W>& V) {
  constexpr LightingModel M = Kernel::model;
  constexpr bool S = Kernel::specular;
  TermsL<T, W> terms;
  if constexpr (Kernel::ambient) terms.ambient = splat<T, W>(material.material.ka * lights.ambient);
  if constexpr (Kernel::lightSet == LightSet::SingleDirectional) {
    addLight<M, S>(terms, material, N, V, sampleLight<W>(lights.directional[0]));
  } else {
    for (const LightSample<T>& d : lights.directional) addLight<M, S>(terms, material, N, V, sampleLight<W>(d));
    if constexpr (Kernel::lightSet == LightSet::Mixed)
      for (const PointLightT<T>& p : lights.point) addLight<M, S>(terms, material, N, V, sampleLight(p, P));
  }
  return terms;
}

}  // namespace valo::scene
