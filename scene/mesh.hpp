#pragma once
// An indexed triangle mesh: what the rasterizer draws and what the reference ray-casts for the
// flat, gouraud and phong surfaces. Positions are float, as a GPU receives them, so both sides of
// valo see exactly the same vertices.

#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

namespace valo::scene {

struct Bounds {
  glm::dvec3 min{std::numeric_limits<double>::infinity()};
  glm::dvec3 max{-std::numeric_limits<double>::infinity()};

  bool empty() const { return min.x > max.x; }
  void extend(const glm::dvec3& p) {
    min = glm::min(min, p);
    max = glm::max(max, p);
  }
  void extend(const Bounds& b) {
    min = glm::min(min, b.min);
    max = glm::max(max, b.max);
  }
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;     // one unit normal per vertex
  std::vector<glm::uvec3> triangles;  // counter-clockwise seen from the front
  // Every edge is shared by exactly two triangles that traverse it in opposite directions (after
  // welding equal positions), so back faces are never visible from outside: back-face culling is
  // exact and a primary hit on a back face is a leak.
  bool closed = false;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return triangles.size(); }
  Bounds bounds() const;
};

// The generalized winding number of the mesh about `point` (Jacobson et al., "Robust
// Inside-Outside Segmentation using Generalized Winding Numbers", SIGGRAPH 2013): the signed solid
// angles of its triangles over 4 pi, each by Van Oosterom and Strackee's formula, in double. For a
// closed mesh it is 1 inside and 0 outside, whatever the triangles' sizes.
double windingNumber(const Mesh& mesh, const glm::dvec3& point);

}  // namespace valo::scene
