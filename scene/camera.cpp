#include "scene/camera.hpp"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/unit_vector.hpp"

namespace valo::scene {

Camera::Frame Camera::frame() const {
  const glm::dvec3 back = unitVector(position - target);
  const glm::dvec3 right = unitVector(glm::cross(unitVector(up), back));
  return {right, glm::cross(back, right), back};
}

// gluLookAt's matrix (glm::lookAtRH), from the frame above: glm normalizes target − position by
// squaring it, which overflows for a target 1e154 away.
glm::dmat4 Camera::viewFromWorld() const {
  const Frame f = frame();
  glm::dmat4 m(1.0);
  for (int i = 0; i < 3; ++i) m[i][0] = f.right[i], m[i][1] = f.up[i], m[i][2] = f.back[i];
  m[3][0] = -glm::dot(f.right, position), m[3][1] = -glm::dot(f.up, position), m[3][2] = -glm::dot(f.back, position);
  return m;
}

glm::dmat4 Camera::clipFromView() const { return glm::perspectiveRH_NO(glm::radians(fovYDeg), aspect(), near, far); }

Camera::PrimaryRays Camera::primaryRays() const {
  // The image plane at distance 1 spans [-a t, a t] x [-t, t] with t = tan(fov_y / 2); row 0 is
  // at the top (+t). This is the inverse of clipFromView's projection followed by GL's viewport
  // transform and the row flip, so both sides of valo agree on where a pixel centre is.
  const double t = std::tan(glm::radians(fovYDeg) * 0.5);
  const Frame f = frame();
  return {f.right, f.up, f.back, 2.0 * t * aspect() / width, 2.0 * t / height, 0.5 * width, 0.5 * height};
}

}  // namespace valo::scene
