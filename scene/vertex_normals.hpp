#pragma once
// Vertex normals for meshes whose file has none: angle-weighted averages of the face normals
// (Thürmer and Wüthrich, "Computing vertex normals from polygonal meshes", JGT 1998), split at
// creases so hard edges stay hard; or, the thesis' definition, their plain average.

#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.hpp"

namespace valo::scene {

// `positions` must be welded (one entry per distinct position) and `triangles` index them.
// Around each vertex, faces are grouped by walking across the edges at which neighbouring face
// normals differ by at most `creaseAngleDeg`; each group becomes one output vertex whose normal is
// the sum of its faces' unit normals weighted by the face's interior angle at the vertex
// (Weighting::Angle) or not weighted (Weighting::Uniform).
// Degenerate (zero-area) faces join no group; their corners take the vertex's normal averaged
// over all its faces. The result has the input's triangles (same order) over the split vertices.
enum class Weighting { Angle, Uniform };
Mesh smoothNormals(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                   double creaseAngleDeg, Weighting weighting = Weighting::Angle);

// `mesh` with the plain face-average normals (the thesis' vertex normal): positions welded,
// averaged across edges up to `creaseAngleDeg`, the triangles in their order, `closed` kept.
Mesh faceAverageNormals(const Mesh& mesh, double creaseAngleDeg);

}  // namespace valo::scene
