#pragma once
// Tessellators: how the rasterizer (and the reference's flat/gouraud/phong surfaces) turn an
// analytic shape into triangles. Every tessellation is closed where the shape is, wound
// counter-clockwise seen from outside, and carries the shape's exact normal at each vertex.

#include <optional>
#include <string>
#include <variant>

#include "scene/mesh.hpp"
#include "scene/shape.hpp"

namespace valo::scene {

// Latitude-longitude sphere: `segments` around the axis, `rings` bands from pole to pole.
struct UvSphereTessellation {
  int segments = 32;
  int rings = 16;
};

// Icosahedron subdivided `subdivisions` times (each step splits every triangle into four).
struct IcosphereTessellation {
  int subdivisions = 3;
};

// `major` segments around the torus' axis, `minor` around its tube.
struct TorusTessellation {
  int major = 48;
  int minor = 24;
};

// A grid of segments x segments cells.
struct PlaneTessellation {
  int segments = 1;
};

// std::monostate: an imported mesh, drawn as it is.
using Tessellation =
    std::variant<std::monostate, UvSphereTessellation, IcosphereTessellation, TorusTessellation, PlaneTessellation>;

Mesh tessellate(const Sphere& sphere, const UvSphereTessellation& t);
Mesh tessellate(const Sphere& sphere, const IcosphereTessellation& t);
Mesh tessellate(const Torus& torus, const TorusTessellation& t);
Mesh tessellate(const Plane& plane, const PlaneTessellation& t);

// The default tessellation of a shape, and the one `--tessellation N` asks for: N segments
// around, N/2 rings for a UV sphere (and an icosphere becomes a UV sphere), N x N/2 for a torus,
// N x N cells for a plane. A mesh is never re-tessellated.
Tessellation defaultTessellation(const Shape& shape);
Tessellation tessellationForSegments(const Shape& shape, int n);

std::string describe(const Tessellation& t);

// How many triangles tessellate() makes, computed without making them (0 for a mesh: it has
// its own count), so that a size typo is refused before anything is allocated.
long long triangleCount(const Tessellation& t);

}  // namespace valo::scene
