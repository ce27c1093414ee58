#include "scene/vertex_normals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>

#include "scene/weld.hpp"

namespace valo::scene {
namespace {

// Union-find over triangle corners (corner 3f + k is corner k of face f).
class Corners {
 public:
  explicit Corners(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  std::uint32_t find(std::uint32_t c) {
    while (parent_[c] != c) c = parent_[c] = parent_[parent_[c]];
    return c;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);  // smallest corner is the root: deterministic
  }

 private:
  std::vector<std::uint32_t> parent_;
};

struct EdgeUse {
  std::uint64_t key;  // (low vertex, high vertex)
  std::uint32_t face;
  std::uint8_t corner;  // the corner at the edge's low vertex; the high one is the next or previous
  std::uint8_t other;

  bool operator<(const EdgeUse& e) const { return key != e.key ? key < e.key : face < e.face; }
};

}  // namespace

Mesh smoothNormals(const std::vector<glm::vec3>& positions, const std::vector<glm::uvec3>& triangles,
                   double creaseAngleDeg, Weighting weighting) {
  const std::size_t faces = triangles.size();
  std::vector<glm::dvec3> faceNormal(faces);
  std::vector<double> cornerAngle(faces * 3);
  std::vector<bool> degenerate(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    const glm::dvec3 p[3] = {positions[triangles[f].x], positions[triangles[f].y], positions[triangles[f].z]};
    const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
    const double length = glm::length(n);
    degenerate[f] = !(length > 0);
    faceNormal[f] = degenerate[f] ? glm::dvec3(0) : n / length;
    for (int k = 0; k < 3; ++k) {
      // atan2(|a x b|, a . b) is accurate for angles near 0 and pi, unlike acos of a dot product.
      const glm::dvec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
      cornerAngle[3 * f + k] = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
    }
  }

  std::vector<EdgeUse> uses;
  uses.reserve(faces * 3);
  for (std::size_t f = 0; f < faces; ++f) {
    if (degenerate[f]) continue;
    for (std::uint8_t k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles[f][k], b = triangles[f][(k + 1) % 3];
      const std::uint8_t ka = k, kb = static_cast<std::uint8_t>((k + 1) % 3);
      const bool aLow = a < b;
      uses.push_back({(std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), static_cast<std::uint32_t>(f),
                      aLow ? ka : kb, aLow ? kb : ka});
    }
  }
  std::sort(uses.begin(), uses.end());

  const double cosCrease = std::cos(creaseAngleDeg * std::numbers::pi / 180.0);
  Corners corners(faces * 3);
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i;
    while (j < uses.size() && uses[j].key == uses[i].key) ++j;
    for (std::size_t x = i; x < j; ++x)
      for (std::size_t y = x + 1; y < j; ++y) {
        const EdgeUse &e = uses[x], &g = uses[y];
        if (glm::dot(faceNormal[e.face], faceNormal[g.face]) < cosCrease) continue;  // a hard edge
        corners.unite(3 * e.face + e.corner, 3 * g.face + g.corner);
        corners.unite(3 * e.face + e.other, 3 * g.face + g.other);
      }
    i = j;
  }

  // Sum each group's weighted face normals at its root corner, and every face at each position
  // for the corners of degenerate faces.
  std::vector<glm::dvec3> groupSum(faces * 3, glm::dvec3(0));
  std::vector<glm::dvec3> positionSum(positions.size(), glm::dvec3(0));
  for (std::uint32_t c = 0; c < faces * 3; ++c) {
    const glm::dvec3 weighted = (weighting == Weighting::Angle ? cornerAngle[c] : 1.0) * faceNormal[c / 3];
    groupSum[corners.find(c)] += weighted;
    positionSum[triangles[c / 3][c % 3]] += weighted;
  }

  Mesh mesh;
  mesh.triangles.resize(faces);
  std::vector<std::uint32_t> vertexOfRoot(faces * 3, UINT32_MAX);
  for (std::uint32_t c = 0; c < faces * 3; ++c) {
    const std::uint32_t root = corners.find(c);
    std::uint32_t& vertex = vertexOfRoot[root];
    if (vertex == UINT32_MAX) {
      const std::uint32_t p = triangles[c / 3][c % 3];
      glm::dvec3 n = groupSum[root];
      if (!(glm::length(n) > 0)) n = positionSum[p];
      // A vertex that only degenerate faces use covers no pixel: any unit normal will do.
      n = glm::length(n) > 0 ? glm::normalize(n) : glm::dvec3(0, 0, 1);
      vertex = static_cast<std::uint32_t>(mesh.positions.size());
      mesh.positions.push_back(positions[p]);
      mesh.normals.emplace_back(n);
    }
    mesh.triangles[c / 3][c % 3] = vertex;
  }
  return mesh;
}

Mesh faceAverageNormals(const Mesh& mesh, double creaseAngleDeg) {
  const Welding w = weldPositions(mesh.positions);
  std::vector<glm::vec3> welded(w.count);
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) welded[w.idOf[v]] = mesh.positions[v];
  std::vector<glm::uvec3> triangles(mesh.triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) triangles[t][k] = w.idOf[mesh.triangles[t][k]];
  Mesh out = smoothNormals(welded, triangles, creaseAngleDeg, Weighting::Uniform);
  out.closed = mesh.closed;
  return out;
}

}  // namespace valo::scene
