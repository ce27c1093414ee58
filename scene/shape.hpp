#pragma once
// The shapes a scene object can have: analytic shapes with an exact description (what the
// reference's `exact` surface intersects), and imported meshes. Each analytic shape is defined in
// the object's own space; the object's transform places it in the world.

#include <filesystem>
#include <memory>
#include <variant>

#include <glm/glm.hpp>

#include "scene/mesh.hpp"

namespace valo::scene {

struct Sphere {
  glm::dvec3 center{0, 0, 0};
  double radius = 1;
};

// A finite rectangle through `center` with unit normal `normal`, `size` wide along its tangent u
// and deep along its bitangent w (see planeFrame).
struct Plane {
  glm::dvec3 center{0, 0, 0};
  glm::dvec3 normal{0, 1, 0};
  glm::dvec2 size{1, 1};
};

// A ring torus around the unit `axis` through `center`: the tube of radius minorRadius around the
// circle of radius majorRadius (minorRadius < majorRadius).
struct Torus {
  glm::dvec3 center{0, 0, 0};
  glm::dvec3 axis{0, 1, 0};
  double majorRadius = 1;
  double minorRadius = 0.25;
};

// How an imported mesh gets its vertex normals.
enum class NormalSource {
  Auto,      // the file's normals when it has them, generated otherwise
  File,      // the file's normals (an error when it has none)
  Generate,  // always generated (angle-weighted, split at creases)
};

struct MeshImportOptions {
  NormalSource normals = NormalSource::Auto;
  // Edges whose faces meet at more than this dihedral angle are hard: normals are not averaged
  // across them. 180 smooths everything.
  double creaseAngleDeg = 60;

  bool operator==(const MeshImportOptions&) const = default;
};

struct MeshShape {
  std::filesystem::path path;          // as written in the scene file
  std::filesystem::path resolvedPath;  // where it was found
  MeshImportOptions options;
  std::shared_ptr<const Mesh> mesh;  // object space, shared by objects that use the same file
};

using Shape = std::variant<Sphere, Plane, Torus, MeshShape>;

// A right-handed orthonormal frame (u, n, w) with n the given unit normal: the shortest-arc
// rotation of the object-space frame (x, y, z), so that +y maps to n. For n = -y it is the
// half turn about x. Used for the plane's tangents and the torus' axis.
struct AxisFrame {
  glm::dvec3 u, n, w;
};
AxisFrame axisFrame(const glm::dvec3& unitAxis);

const char* shapeName(const Shape& shape);

}  // namespace valo::scene
