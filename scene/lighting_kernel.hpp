#pragma once
// The lighting equation specialized at compile time on what a scene needs (CONTRIBUTING.md, "Code style" 9): no
// specular work when every k_s is 0, no ambient term when I_a is 0, constant L when all lights are
// directional, and a single-light path. The features are analysed once per frame and select one
// instantiation; nothing is decided per pixel.

#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "scene/lighting.hpp"
#include "scene/scene.hpp"

namespace valo::scene {

enum class LightSet {
  SingleDirectional,  // one directional light: L and I constant
  Directional,        // only directional lights: L and I constant per light
  Mixed,              // point lights too: L and attenuation per shaded point
};

struct LightingFeatures {
  LightingModel model = LightingModel::Phong;
  bool specular = true;  // some object has k_s != 0
  bool ambient = true;   // I_a != 0
  LightSet lights = LightSet::Mixed;

  static LightingFeatures of(const Scene& scene, LightingModel model);
  static LightingFeatures general(LightingModel model) { return {model, true, true, LightSet::Mixed}; }
  // The scene's own features, or the general kernel when specialization is off.
  static LightingFeatures select(const Scene& scene, bool specialize) {
    return specialize ? of(scene, scene.lightingModel) : general(scene.lightingModel);
  }
  // One line per specialization that applies, for --explain.
  std::vector<std::string> explain() const;
};

// The scene's lights in the evaluator's number type, with each directional light's L and I
// computed once per frame.
template <typename T>
struct PreparedLights {
  Vec3<T> ambient{0};
  std::vector<LightSample<T>> directional;
  std::vector<PointLightT<T>> point;

  static PreparedLights of(const Scene& scene) {
    PreparedLights p;
    p.ambient = Vec3<T>(scene.ambient);
    for (const Light& light : scene.lights) {
      if (const auto* d = std::get_if<DirectionalLight>(&light))
        p.directional.push_back(
            sampleLight(DirectionalLightT<T>{Vec3<T>(d->direction), Vec3<T>(d->intensity)}, Vec3<T>(0)));
      else
        p.point.push_back(std::get<PointLightT<T>>(lightCast<T>(light)));
    }
    return p;
  }
};

template <LightingModel M, bool Specular, bool Ambient, LightSet S>
struct LightingKernel {
  static constexpr LightingModel model = M;
  static constexpr bool specular = Specular, ambient = Ambient;
  static constexpr LightSet lightSet = S;

  template <typename T>
  static LightingTerms<T> shade(const PreparedLights<T>& lights, const MaterialT<T>& material, const Vec3<T>& P,
                                const Vec3<T>& N, const Vec3<T>& V) {
    LightingTerms<T> terms;
    if constexpr (Ambient) terms.ambient = material.ka * lights.ambient;
    if constexpr (S == LightSet::SingleDirectional) {
      addLight<M, Specular>(terms, material, N, V, lights.directional[0]);
    } else {
      for (const LightSample<T>& d : lights.directional) addLight<M, Specular>(terms, material, N, V, d);
      if constexpr (S == LightSet::Mixed)
        for (const PointLightT<T>& p : lights.point) addLight<M, Specular>(terms, material, N, V, sampleLight(p, P));
    }
    return terms;
  }
};

// Calls fn(LightingKernel<...>{}) with the instantiation the features select.
template <typename F>
decltype(auto) dispatchLighting(const LightingFeatures& f, F&& fn) {
  const auto withLights = [&](auto model, auto specular, auto ambient) -> decltype(auto) {
    constexpr LightingModel m = decltype(model)::value;
    constexpr bool s = decltype(specular)::value, a = decltype(ambient)::value;
    switch (f.lights) {
      case LightSet::SingleDirectional:
        return fn(LightingKernel<m, s, a, LightSet::SingleDirectional>{});
      case LightSet::Directional:
        return fn(LightingKernel<m, s, a, LightSet::Directional>{});
      default:
        return fn(LightingKernel<m, s, a, LightSet::Mixed>{});
    }
  };
  const auto withAmbient = [&](auto model, auto specular) -> decltype(auto) {
    return f.ambient ? withLights(model, specular, std::true_type{}) : withLights(model, specular, std::false_type{});
  };
  const auto withSpecular = [&](auto model) -> decltype(auto) {
    return f.specular ? withAmbient(model, std::true_type{}) : withAmbient(model, std::false_type{});
  };
  using Phong = std::integral_constant<LightingModel, LightingModel::Phong>;
  using Blinn = std::integral_constant<LightingModel, LightingModel::BlinnPhong>;
  return f.model == LightingModel::Phong ? withSpecular(Phong{}) : withSpecular(Blinn{});
}

}  // namespace valo::scene
