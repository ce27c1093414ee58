#pragma once
// The pinhole camera of docs/conventions.md: looks down its own -Z (OpenGL convention); pixel (i, j) has
// j = 0 at the top row and is sampled at its centre (i + 0.5, j + 0.5).

#include <glm/glm.hpp>

namespace valo::scene {

struct Camera {
  glm::dvec3 position{0, 0, 4};
  glm::dvec3 target{0, 0, 0};
  glm::dvec3 up{0, 1, 0};
  double fovYDeg = 40;  // full vertical field of view
  int width = 1280;
  int height = 720;
  double near = 0.1;
  double far = 100;

  double aspect() const { return double(width) / double(height); }

  // The camera's orthonormal frame in world space: right, up and back (= -viewing direction).
  struct Frame {
    glm::dvec3 right, up, back;
  };
  Frame frame() const;

  // World -> view (camera at the origin looking down -Z), as gluLookAt.
  glm::dmat4 viewFromWorld() const;
  // View -> clip, as gluPerspective (GL's depth range [-1, 1] in NDC).
  glm::dmat4 clipFromView() const;
  glm::dmat4 clipFromWorld() const { return clipFromView() * viewFromWorld(); }

  // The primary rays of a width x height image, with the per-frame work (frame, tan) done once.
  struct PrimaryRays {
    glm::dvec3 right, up, back;
    double scaleX, scaleY;  // tan(fov_y / 2) * aspect * 2 / width, tan(fov_y / 2) * 2 / height
    double halfWidth, halfHeight;

    // The world-space direction through the image point (x, y), in pixels from the top-left
    // corner (the centre of pixel (i, j) is (i + 0.5, j + 0.5)), scaled so its component along
    // the viewing direction is 1: the ray parameter is then the view depth, and the near and far
    // planes are at t = near and t = far.
    glm::dvec3 throughPixel(double x, double y) const {
      return (x - halfWidth) * scaleX * right + (halfHeight - y) * scaleY * up - back;
    }
    // The same, unit length.
    glm::dvec3 direction(double x, double y) const { return glm::normalize(throughPixel(x, y)); }
  };
  PrimaryRays primaryRays() const;

  glm::dvec3 rayDirection(double x, double y) const { return primaryRays().direction(x, y); }
};

}  // namespace valo::scene
