#pragma once
// Mesh files (OBJ, PLY, glTF, STL, and any of them gzip-compressed as .gz) through Assimp: the
// only code that includes Assimp.

#include <filesystem>

#include "scene/mesh.hpp"
#include "scene/mesh_topology.hpp"
#include "scene/shape.hpp"

namespace valo::scene {

struct ImportedMesh {
  Mesh mesh;                         // welded, with unit vertex normals
  bool normalsFromFile = false;      // false: generated (vertex_normals.hpp)
  std::size_t droppedTriangles = 0;  // triangles with two corners at one welded position
  MeshTopology topology;
};

// Reads, validates, welds and (where needed) generates normals. A missing, unreadable or broken
// file (no triangles, an index out of range, a non-finite coordinate) throws InputError naming it.
ImportedMesh importMesh(const std::filesystem::path& file, const MeshImportOptions& options);

}  // namespace valo::scene
