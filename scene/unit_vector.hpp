#pragma once
// v / |v| without overflow or underflow. glm::normalize squares the components: |v|² of
// [1e154, 1e154, 1.5e154] is inf in double (and the direction became 0: a light that lit
// nothing), and that of [1e-320, 0, 0] is 0. Divided by its largest component first, every
// finite non-zero vector has a unit direction (the scaling is exact when it is a power of two;
// otherwise it costs one rounding, well below the normalization's own).

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

namespace valo::scene {

// The zero vector stays zero; a non-finite one gives NaN.
inline glm::dvec3 unitVector(const glm::dvec3& v) {
  const double largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  if (largest == 0) return glm::dvec3(0);
  const glm::dvec3 s = v / largest;
  return s / std::sqrt(glm::dot(s, s));
}

}  // namespace valo::scene
