#include "scene/mesh_topology.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include "scene/weld.hpp"

namespace valo::scene {

MeshTopology analyzeTopology(const Mesh& mesh) {
  const Welding w = weldPositions(mesh.positions);

  // One record per directed edge: the undirected key (low id, high id) and the direction bit.
  std::vector<std::uint64_t> records;
  records.reserve(mesh.triangles.size() * 3);
  MeshTopology t;
  for (const glm::uvec3& tri : mesh.triangles) {
    const std::uint32_t v[3] = {w.idOf[tri.x], w.idOf[tri.y], w.idOf[tri.z]};
    if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) {
      ++t.degenerateTriangles;
      continue;
    }
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = v[e], b = v[(e + 1) % 3];
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      records.push_back((lo << 33) | (hi << 1) | (a < b ? 0u : 1u));
    }
  }
  std::sort(records.begin(), records.end());
  for (std::size_t i = 0; i < records.size();) {
    std::size_t j = i;
    std::size_t forward = 0;
    while (j < records.size() && (records[j] >> 1) == (records[i] >> 1)) forward += (records[j++] & 1u) == 0;
    const std::size_t uses = j - i;
    ++t.edges;
    if (uses == 1)
      ++t.boundaryEdges;
    else if (uses > 2)
      ++t.nonManifoldEdges;
    else if (forward != 1)
      ++t.misorientedEdges;
    i = j;
  }
  return t;
}

}  // namespace valo::scene
