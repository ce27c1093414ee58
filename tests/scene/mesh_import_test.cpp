// Mesh import on the public test meshes (../shared/meshes) and on broken files the test writes.
// Hard edges are found independently here, from the file's own vertices and faces.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <zlib.h>

#include "scene/error.hpp"
#include "scene/mesh_import.hpp"
#include "tests/scratch.hpp"

namespace valo::scene {
namespace {

namespace fs = std::filesystem;
const fs::path kMeshes = VALO_SHARED_MESHES;

// A minimal reader of "v x y z" and "f a b c" lines (1-based), independent of Assimp.
struct ObjFile {
  std::vector<glm::dvec3> v;
  std::vector<glm::uvec3> f;
};
ObjFile readObj(const fs::path& file) {
  ObjFile obj;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      glm::dvec3 p;
      s >> p.x >> p.y >> p.z;
      obj.v.push_back(p);
    } else if (tag == "f") {
      glm::uvec3 t;
      std::string a, b, c;
      s >> a >> b >> c;
      t = {std::stoul(a) - 1, std::stoul(b) - 1, std::stoul(c) - 1};
      obj.f.push_back(t);
    }
  }
  return obj;
}

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = test::scratchPath(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string importError(const fs::path& file) {
  try {
    importMesh(file, {});
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MeshImport, FandiskKeepsItsHardEdges) {
  const fs::path file = kMeshes / "fandisk.obj";
  const ObjFile obj = readObj(file);
  const ImportedMesh imported = importMesh(file, {NormalSource::Auto, 60});
  const Mesh& m = imported.mesh;
  ASSERT_EQ(m.triangleCount(), obj.f.size()) << "triangles must keep the file's order";
  EXPECT_FALSE(imported.normalsFromFile);
  EXPECT_TRUE(m.closed);

  // Dihedral angles from the file: edge -> its two faces.
  std::map<std::pair<unsigned, unsigned>, std::vector<std::size_t>> faces;
  for (std::size_t t = 0; t < obj.f.size(); ++t)
    for (int k = 0; k < 3; ++k) faces[std::minmax(obj.f[t][k], obj.f[t][(k + 1) % 3])].push_back(t);
  const auto faceNormal = [&](std::size_t t) {
    const glm::dvec3 a = obj.v[obj.f[t].x], b = obj.v[obj.f[t].y], c = obj.v[obj.f[t].z];
    return glm::normalize(glm::cross(b - a, c - a));
  };
  const auto cornerOf = [&](std::size_t t, unsigned fileVertex) {
    for (int k = 0; k < 3; ++k)
      if (obj.f[t][k] == fileVertex) return m.triangles[t][k];
    return ~0u;
  };
  int hard = 0, smooth = 0;
  for (const auto& [edge, ts] : faces) {
    ASSERT_EQ(ts.size(), 2u);
    const double angle = glm::degrees(std::acos(std::clamp(glm::dot(faceNormal(ts[0]), faceNormal(ts[1])), -1.0, 1.0)));
    for (unsigned fileVertex : {edge.first, edge.second}) {
      const unsigned a = cornerOf(ts[0], fileVertex), b = cornerOf(ts[1], fileVertex);
      if (angle > 65) {
        // Across a hard edge the two sides must not share a normal, and each side's normal
        // stays on its own side of the edge.
        ++hard;
        EXPECT_NE(a, b) << "hard edge " << edge.first << "-" << edge.second << " (" << angle << " deg) was smoothed";
        EXPECT_LT(glm::dot(glm::dvec3(m.normals[a]), glm::dvec3(m.normals[b])), std::cos(glm::radians(30.0)));
      } else if (angle < 55) {
        ++smooth;  // a smooth edge never splits its vertices
        EXPECT_EQ(a, b) << "smooth edge " << edge.first << "-" << edge.second << " (" << angle << " deg) was split";
      }
    }
  }
  EXPECT_GT(hard, 1000) << "fandisk has about 667 edges over 80 degrees";
  EXPECT_GT(smooth, 0);

  // With the crease at 180 degrees nothing is split: one vertex per position.
  const ImportedMesh smoothAll = importMesh(file, {NormalSource::Generate, 180});
  EXPECT_EQ(smoothAll.mesh.vertexCount(), obj.v.size());
  EXPECT_GT(m.vertexCount(), obj.v.size());
}

TEST(MeshImport, BunnyNormalsAreUnitEverywhere) {
  const ImportedMesh imported = importMesh(kMeshes / "stanford-bunny.obj", {});
  EXPECT_EQ(imported.mesh.triangleCount(), 69451u);
  EXPECT_FALSE(imported.mesh.closed) << "the bunny's base has holes";
  EXPECT_EQ(imported.topology.boundaryEdges, 223u);
  int bad = 0;
  for (const glm::vec3& n : imported.mesh.normals)
    if (!(std::abs(glm::length(glm::dvec3(n)) - 1) < 1e-6)) ++bad;
  EXPECT_EQ(bad, 0) << "normals that are not unit length (or NaN)";
}

TEST(MeshImport, FileNormalsAreKeptAndSplitVertices) {
  const ImportedMesh cube = importMesh(kMeshes / "cube.obj", {});
  EXPECT_TRUE(cube.normalsFromFile);
  EXPECT_TRUE(cube.mesh.closed);
  EXPECT_EQ(cube.mesh.triangleCount(), 48u);
  for (std::size_t t = 0; t < cube.mesh.triangleCount(); ++t) {
    const auto& tri = cube.mesh.triangles[t];
    const glm::dvec3 a(cube.mesh.positions[tri.x]), b(cube.mesh.positions[tri.y]), c(cube.mesh.positions[tri.z]);
    EXPECT_GT(glm::dot(glm::normalize(glm::cross(b - a, c - a)), glm::dvec3(cube.mesh.normals[tri.x])), 0.999)
        << "triangle " << t << ": a cube face's normal is its face normal";
  }
  EXPECT_EQ(importMesh(kMeshes / "cube.obj", {NormalSource::Generate, 60}).normalsFromFile, false);
}

TEST(MeshImport, SpotIsClosedAndGzippedPlyReads) {
  EXPECT_TRUE(importMesh(kMeshes / "spot.obj", {}).mesh.closed);

  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const fs::path gz = test::scratchPath("tetra.ply.gz");
  gzFile out = gzopen(gz.c_str(), "wb");
  gzwrite(out, ply.data(), static_cast<unsigned>(ply.size()));
  gzclose(out);
  const ImportedMesh tetra = importMesh(gz, {});
  EXPECT_EQ(tetra.mesh.triangleCount(), 4u);
  EXPECT_TRUE(tetra.mesh.closed);
}

TEST(MeshImport, StanfordDecimatedDragonImportsDespiteItsTopology) {
  const ImportedMesh dragon = importMesh(kMeshes / "stanford-dragon-vrip-res2.ply.gz", {});
  EXPECT_GT(dragon.mesh.triangleCount(), 200000u);
  EXPECT_FALSE(dragon.mesh.closed);
  EXPECT_GT(dragon.topology.nonManifoldEdges, 0u);
  for (const glm::vec3& n : dragon.mesh.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);
}

TEST(MeshImport, BrokenFilesNameTheFileAndTheProblem) {
  const fs::path badIndex = writeTemp("bad-index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99\n");
  EXPECT_NE(importError(badIndex).find(badIndex.string()), std::string::npos) << importError(badIndex);

  const fs::path nan = writeTemp("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(importError(nan).find(nan.string() + ": vertex 1 has a non-finite coordinate"), std::string::npos)
      << importError(nan);

  const fs::path empty = writeTemp("empty.obj", "# nothing here\n");
  EXPECT_NE(importError(empty).find(empty.string()), std::string::npos) << importError(empty);

  const fs::path missing = test::scratchPath("does-not-exist.obj");
  EXPECT_EQ(importError(missing), missing.string() + ": no such file");

  const fs::path notGzip = writeTemp("not-gzip.ply.gz", "this is not gzip data at all");
  EXPECT_NE(importError(notGzip).find(notGzip.string()), std::string::npos) << importError(notGzip);
}

// Assimp's PLY reader loops forever on some malformed headers (the fuzz target found one with a
// line Assimp does not know and a NUL byte), so valo reads the header first: each malformed line
// is named, by number and content, in a one-line error.
TEST(MeshImport, MalformedPlyHeadersNameTheirFirstBadLine) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const struct {
    const char* name;
    std::string header, expected;
  } cases[] = {
      {"unknown-line.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nprop float x\nproperty float y\nproperty float z\n" + faces,
       "PLY header line 4 ('prop float x'): not a format, element, property, comment, obj_info or end_header line"},
      {"nul-byte.ply",
       std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\0\nproperty float y\nproperty float z\n",
                   90) +
           faces,
       "PLY header line 4 ('property float x?'): holds a NUL byte"},
      {"bad-type.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty real x\n" + faces,
       "PLY header line 4 ('property real x'): not 'property TYPE NAME' or 'property list TYPE TYPE NAME'"},
      {"property-first.ply", "ply\nformat ascii 1.0\nproperty float x\nelement vertex 3\n" + faces,
       "PLY header line 3 ('property float x'): a property before any element"},
      {"no-format.ply", "ply\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n" + faces,
       "PLY header line 8 ('end_header'): the header has no format line"},
      {"bad-format.ply", "ply\nformat text 1.0\n" + faces,
       "PLY header line 2 ('format text 1.0'): not 'format ascii|binary_little_endian|binary_big_endian VERSION'"},
      {"bad-count.ply", "ply\nformat ascii 1.0\nelement vertex three\n" + faces,
       "PLY header line 3 ('element vertex three'): not 'element NAME COUNT'"},
  };
  for (const auto& c : cases) {
    const fs::path file = writeTemp(c.name, c.header + body);
    EXPECT_EQ(importError(file), file.string() + ": " + c.expected);
  }
  // Well-formed lines that never reach end_header within 64 KiB.
  std::string endless = "ply\nformat ascii 1.0\n";
  while (endless.size() < (1 << 16)) endless += "comment the header goes on\n";
  const fs::path file = writeTemp("endless.ply", endless + body);
  EXPECT_EQ(importError(file), file.string() + ": PLY header has no end_header line in its first 64 KiB");
  // The same header, well formed, with the comment and obj_info lines PLY allows (and CRLF
  // line ends), imports.
  const fs::path good = writeTemp("good.ply",
                                  "ply\r\nformat ascii 1.0\r\ncomment by hand\r\nobj_info a triangle\r\nelement vertex "
                                  "3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
                                  "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n" +
                                      body);
  EXPECT_EQ(importError(good), "(no error)");
}

}  // namespace
}  // namespace valo::scene
