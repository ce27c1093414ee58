#pragma once
// Light sources, templated over the number type: the scene holds them in double, the software
// rasterizer evaluates them in float (CONTRIBUTING.md, "Code style" 4).

#include <variant>

#include <glm/glm.hpp>

namespace valo::scene {

template <typename T>
using Vec3 = glm::vec<3, T, glm::defaultp>;

// Light arriving from infinitely far away along `direction` (the direction of travel: the
// vector towards the light is L = -direction, normalized).
template <typename T>
struct DirectionalLightT {
  Vec3<T> direction{0, -1, 0};
  Vec3<T> intensity{1, 1, 1};
};

// A point light; `attenuation` holds [c, l, q] of the factor 1 / (c + l d + q d^2), and is
// [1, 0, 0] (no attenuation) unless the scene asks for it.
template <typename T>
struct PointLightT {
  Vec3<T> position{0, 0, 0};
  Vec3<T> intensity{1, 1, 1};
  Vec3<T> attenuation{1, 0, 0};
};

template <typename T>
using LightT = std::variant<PointLightT<T>, DirectionalLightT<T>>;

using DirectionalLight = DirectionalLightT<double>;
using PointLight = PointLightT<double>;
using Light = LightT<double>;

// The same light in another number type (double -> float for the rasterizer).
template <typename U, typename T>
LightT<U> lightCast(const LightT<T>& light) {
  return std::visit(
      [](const auto& l) -> LightT<U> {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, PointLightT<T>>)
          return PointLightT<U>{Vec3<U>(l.position), Vec3<U>(l.intensity), Vec3<U>(l.attenuation)};
        else
          return DirectionalLightT<U>{Vec3<U>(l.direction), Vec3<U>(l.intensity)};
      },
      light);
}

}  // namespace valo::scene
