#pragma once
// Edge topology of a triangle mesh, on welded positions: is it closed and consistently wound?

#include <cstddef>

#include "scene/mesh.hpp"

namespace valo::scene {

struct MeshTopology {
  std::size_t edges = 0;                // distinct undirected edges
  std::size_t boundaryEdges = 0;        // used by one triangle
  std::size_t nonManifoldEdges = 0;     // used by more than two triangles
  std::size_t misorientedEdges = 0;     // used twice in the same direction (inconsistent winding)
  std::size_t degenerateTriangles = 0;  // two corners at the same welded position

  bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0 && misorientedEdges == 0 && edges > 0; }
};

MeshTopology analyzeTopology(const Mesh& mesh);

}  // namespace valo::scene
