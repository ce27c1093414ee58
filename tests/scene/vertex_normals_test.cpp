// The thesis' vertex normal (the plain mean of the adjacent faces' unit normals) against a brute
// force over every face that touches each vertex's position, on a UV sphere whose seam and poles
// repeat positions, and on the cube, whose hard edges a crease angle keeps.
#include <cmath>

#include <gtest/gtest.h>

#include "scene/data_path.hpp"
#include "scene/mesh_import.hpp"
#include "scene/scene.hpp"
#include "scene/tessellation.hpp"
#include "scene/vertex_normals.hpp"

namespace valo::scene {
namespace {

// For each vertex of `mesh`: the normalized sum of the unit normals of every face with a corner
// at the same position (compared exactly), of those within `creaseAngleDeg` of `own` face.
glm::dvec3 bruteForce(const Mesh& mesh, glm::vec3 position, glm::dvec3 own, double creaseAngleDeg) {
  glm::dvec3 sum(0);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    const glm::dvec3 n = glm::cross(b - a, c - a);
    if (!(glm::length(n) > 0)) continue;
    const bool touches =
        mesh.positions[t.x] == position || mesh.positions[t.y] == position || mesh.positions[t.z] == position;
    if (touches && glm::dot(glm::normalize(n), own) >= std::cos(creaseAngleDeg * M_PI / 180) - 1e-12)
      sum += glm::normalize(n);
  }
  return glm::normalize(sum);
}

glm::dvec3 faceNormal(const Mesh& m, std::size_t t) {
  const glm::uvec3 tri = m.triangles[t];
  const glm::dvec3 a(m.positions[tri.x]), b(m.positions[tri.y]), c(m.positions[tri.z]);
  return glm::normalize(glm::cross(b - a, c - a));
}

TEST(FaceAverageNormals, SphereMatchesTheBruteForceMeanAcrossItsSeamAndPoles) {
  const Mesh sphere = tessellate(Sphere{{0, 0, 0}, 1}, UvSphereTessellation{20, 10});
  const Mesh averaged = faceAverageNormals(sphere, 180);
  ASSERT_EQ(averaged.triangles.size(), sphere.triangles.size());
  double worst = 0, fromExact = 0;
  for (std::size_t t = 0; t < averaged.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = averaged.triangles[t][k];
      const glm::vec3 p = averaged.positions[v];
      EXPECT_EQ(p, sphere.positions[sphere.triangles[t][k]]) << "the triangles keep their corners";
      const glm::dvec3 expected = bruteForce(sphere, p, glm::dvec3(p), 180);
      worst = std::max(worst, glm::length(glm::dvec3(averaged.normals[v]) - expected));
      fromExact =
          std::max(fromExact,
                   std::acos(std::min(1.0, glm::dot(glm::dvec3(averaged.normals[v]), glm::normalize(glm::dvec3(p))))));
    }
  EXPECT_LT(worst, 1e-6) << "against the brute-force mean";
  // Not the exact normal (that is the variant's point), but within a segment's angle of it.
  EXPECT_GT(fromExact, 1e-4);
  EXPECT_LT(fromExact, 18 * M_PI / 180);
}

TEST(FaceAverageNormals, CubeKeepsItsHardEdgesUnderItsCreaseAngle) {
  const auto file = DataPath({VALO_SHARED_MESHES}).resolve("cube.obj", {});
  ASSERT_TRUE(file) << "cube.obj on the data path";
  const ImportedMesh cube = importMesh(*file, {});
  const Mesh averaged = faceAverageNormals(cube.mesh, 60);
  EXPECT_EQ(averaged.closed, cube.mesh.closed);
  for (std::size_t t = 0; t < averaged.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 n(averaged.normals[averaged.triangles[t][k]]);
      EXPECT_NEAR(glm::dot(n, faceNormal(averaged, t)), 1, 1e-6) << "triangle " << t << " corner " << k;
    }
  // With no crease each corner is the mean over every face around it: not along the diagonal,
  // since the file's faces are split into unequal numbers of triangles (the plain mean's known
  // dependence on the triangulation, which angle weighting removes; Thürmer and Wüthrich 1998).
  const Mesh rounded = faceAverageNormals(cube.mesh, 180);
  for (std::size_t t = 0; t < rounded.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = rounded.triangles[t][k];
      const glm::dvec3 expected = bruteForce(cube.mesh, rounded.positions[v], faceNormal(rounded, t), 180);
      EXPECT_LT(glm::length(glm::dvec3(rounded.normals[v]) - expected), 1e-6) << "vertex " << v;
    }
}

TEST(FaceAverageNormals, TheSceneVariantReachesTheDrawnMesh) {
  Object ball;
  ball.shape = Sphere{{0, 0, 0}, 1};
  ball.tessellation = UvSphereTessellation{12, 6};
  const Mesh own = objectMesh(ball);
  ball.vertexNormals = VertexNormals::FaceAverage;
  const Mesh averaged = objectMesh(ball);
  ASSERT_EQ(averaged.triangles.size(), own.triangles.size());
  for (std::size_t t = 0; t < own.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const glm::vec3 p = averaged.positions[averaged.triangles[t][k]];
      EXPECT_LT(
          glm::length(glm::dvec3(averaged.normals[averaged.triangles[t][k]]) - bruteForce(own, p, glm::dvec3(p), 180)),
          1e-6);
    }
}

}  // namespace
}  // namespace valo::scene
