#include "scene/mesh_import.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string_view>
#include <tuple>
#include <unordered_map>
#include <vector>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>
#include <fmt/std.h>
#include <zlib.h>
#include <assimp/Importer.hpp>

#include "scene/error.hpp"
#include "scene/unit_vector.hpp"
#include "scene/vertex_normals.hpp"
#include "scene/weld.hpp"

namespace valo::scene {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw InputError(fmt::format("{}: {}", file.string(), what));
}

std::string gunzip(const std::filesystem::path& file) {
  gzFile in = gzopen(file.c_str(), "rb");
  if (!in) fail(file, "cannot open");
  std::string data;
  char buffer[1 << 16];
  int n;
  while ((n = gzread(in, buffer, sizeof buffer)) > 0) data.append(buffer, static_cast<std::size_t>(n));
  int code = Z_OK;
  const char* message = n < 0 ? gzerror(in, &code) : nullptr;
  const std::string error = message ? message : "";
  gzclose(in);
  if (n < 0) fail(file, "not a valid gzip file (" + error + ")");
  return data;
}

// A PLY header (Bourke, "PLY - Polygon File Format"): "ply", then format, element, property,
// comment and obj_info lines, up to end_header. Assimp's PLY reader loops forever on headers that
// break this grammar (one that never ends; a line it does not know, or a NUL byte, found by
// tests/fuzz/mesh_import_fuzz.cpp), so the header is read line by line before Assimp sees the
// file, and the first line that is not PLY is named. A header is a few lines: it must end within
// the file's first 64 KiB.
void checkPlyHeader(std::string_view head, const std::filesystem::path& file) {
  if (!head.starts_with("ply")) return;
  head = head.substr(0, std::size_t(1) << 16);
  static constexpr std::string_view kTypes[] = {"char",  "uchar",  "short",   "ushort", "int",   "uint",
                                                "float", "double", "int8",    "uint8",  "int16", "uint16",
                                                "int32", "uint32", "float32", "float64"};
  const auto isType = [](std::string_view w) {
    return std::find(std::begin(kTypes), std::end(kTypes), w) != std::end(kTypes);
  };
  const auto isCount = [](std::string_view w) {
    return !w.empty() && w.size() <= 10 && std::all_of(w.begin(), w.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  bool format = false, element = false;
  for (int number = 1; !head.empty(); ++number) {
    const std::size_t end = head.find('\n');
    if (end == std::string_view::npos) break;  // a line cut off: no end_header within reach
    std::string_view line = head.substr(0, end);
    head.remove_prefix(end + 1);
    if (line.ends_with('\r')) line.remove_suffix(1);
    const auto bad = [&](std::string_view why) {
      std::string shown(line.substr(0, 40));
      for (char& c : shown)
        if (c < ' ' || c > '~') c = '?';
      fail(file, fmt::format("PLY header line {} ('{}'): {}", number, shown, why));
    };
    if (line.find('\0') != std::string_view::npos) bad("holds a NUL byte");
    std::vector<std::string_view> words;
    for (std::size_t at = 0; at < line.size();) {
      const std::size_t from = line.find_first_not_of(" \t", at);
      if (from == std::string_view::npos) break;
      const std::size_t to = std::min(line.find_first_of(" \t", from), line.size());
      words.push_back(line.substr(from, to - from));
      at = to;
    }
    const std::string_view key = words.empty() ? std::string_view() : words[0];
    if (number == 1) {
      if (line != "ply") bad("the first line must be 'ply'");
    } else if (key == "comment" || key == "obj_info") {
    } else if (key == "format") {
      if (words.size() != 3 ||
          (words[1] != "ascii" && words[1] != "binary_little_endian" && words[1] != "binary_big_endian"))
        bad("not 'format ascii|binary_little_endian|binary_big_endian VERSION'");
      format = true;
    } else if (key == "element") {
      if (words.size() != 3 || !isCount(words[2])) bad("not 'element NAME COUNT'");
      element = true;
    } else if (key == "property") {
      const bool list = words.size() == 5 && words[1] == "list" && isType(words[2]) && isType(words[3]);
      if (!list && !(words.size() == 3 && isType(words[1])))
        bad("not 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      if (!element) bad("a property before any element");
    } else if (key == "end_header") {
      if (!format) bad("the header has no format line");
      return;
    } else {
      bad("not a format, element, property, comment, obj_info or end_header line");
    }
  }
  fail(file, "PLY header has no end_header line in its first 64 KiB");
}

std::string fileStart(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(std::size_t(1) << 16, '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(std::size_t(in.gcount()));
  return head;
}

// What Assimp's validation lets through and its triangulation then aborts on (an assertion in
// Debian's build): faces without indices, and a mesh marked as holding polygons that holds none
// (both from truncated PLY face lists, found by the mesh-import fuzz target).
void checkFaces(const aiScene& scene, const std::filesystem::path& file) {
  for (unsigned m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    bool polygons = false;
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const unsigned n = mesh.mFaces[f].mNumIndices;
      if (n == 0) fail(file, fmt::format("face {} has no vertex indices (a malformed face list)", f));
      polygons = polygons || n > 3;
    }
    if ((mesh.mPrimitiveTypes & aiPrimitiveType_POLYGON) && !polygons)
      fail(file, "is marked as holding polygons but holds none (a malformed face list)");
  }
}

// The triangles of every mesh in the file, node transforms applied, as one corner list.
struct Corners {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty when the file has none
  std::vector<glm::uvec3> triangles;
};

Corners readCorners(const std::filesystem::path& file) {
  if (const std::string why = notAFile(file); !why.empty()) fail(file, why);
  Assimp::Importer importer;
  // Read and have Assimp check its own output (it rejects, for example, face indices past the
  // vertex count); then valo's own checks; then triangulate polygons and flatten the node
  // hierarchy into world coordinates.
  const unsigned flags = aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  if (file.extension() == ".gz") {
    const std::string data = gunzip(file);
    checkPlyHeader(data, file);
    const std::string hint = file.stem().extension().string();  // "x.ply.gz" -> ".ply"
    scene = importer.ReadFileFromMemory(data.data(), data.size(), flags, hint.empty() ? "" : hint.c_str() + 1);
  } else {
    checkPlyHeader(fileStart(file), file);
    scene = importer.ReadFile(file.string(), flags);
  }
  if (!scene || !scene->mRootNode) fail(file, fmt::format("cannot import: {}", importer.GetErrorString()));
  checkFaces(*scene, file);
  scene = importer.ApplyPostProcessing(aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene || !scene->mRootNode) fail(file, fmt::format("cannot import: {}", importer.GetErrorString()));

  Corners c;
  bool allHaveNormals = true;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) allHaveNormals &= scene->mMeshes[m]->HasNormals();
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    const auto base = static_cast<std::uint32_t>(c.positions.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        fail(file, fmt::format("vertex {} has a non-finite coordinate ({}, {}, {})", base + v, p.x, p.y, p.z));
      c.positions.emplace_back(p.x, p.y, p.z);
      if (allHaveNormals) c.normals.emplace_back(mesh.mNormals[v].x, mesh.mNormals[v].y, mesh.mNormals[v].z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines: nothing to shade
      for (unsigned k = 0; k < 3; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices)
          fail(file,
               fmt::format("face {} index {} is out of range ({} vertices)", f, face.mIndices[k], mesh.mNumVertices));
      c.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]);
    }
  }
  if (c.triangles.empty()) fail(file, "has no triangles");
  return c;
}

// A file normal of any finite, non-zero length: 1e30 and 1e-30 are directions too, although
// their squares overflow or underflow float (they were taken for zero and the normals replaced).
bool usable(const glm::vec3& n) {
  return std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z) && n != glm::vec3(0);
}

}  // namespace

ImportedMesh importMesh(const std::filesystem::path& file, const MeshImportOptions& options) {
  Corners c = readCorners(file);
  const bool hasNormals = !c.normals.empty();
  if (options.normals == NormalSource::File && !hasNormals) fail(file, "has no vertex normals (normals: \"file\")");
  bool useFileNormals = hasNormals && options.normals != NormalSource::Generate;
  if (useFileNormals && !std::all_of(c.normals.begin(), c.normals.end(), usable)) {
    if (options.normals == NormalSource::File) fail(file, "has zero-length or non-finite vertex normals");
    useFileNormals = false;  // Auto: generate them instead
  }

  const Welding w = weldPositions(c.positions);
  ImportedMesh result;
  result.normalsFromFile = useFileNormals;
  std::vector<glm::vec3> welded(w.count);
  for (std::size_t v = 0; v < c.positions.size(); ++v) welded[w.idOf[v]] = c.positions[v];

  std::vector<glm::uvec3> triangles;  // over welded positions
  std::vector<std::uint32_t> kept;    // which corner triangle each came from
  triangles.reserve(c.triangles.size());
  for (std::uint32_t t = 0; t < c.triangles.size(); ++t) {
    const glm::uvec3 tri(w.idOf[c.triangles[t].x], w.idOf[c.triangles[t].y], w.idOf[c.triangles[t].z]);
    if (tri.x == tri.y || tri.y == tri.z || tri.z == tri.x) {
      ++result.droppedTriangles;
      continue;
    }
    triangles.push_back(tri);
    kept.push_back(t);
  }
  if (triangles.empty()) fail(file, "has only degenerate triangles");

  if (useFileNormals) {
    // Weld corners that share both position and (normalized) normal.
    Mesh& m = result.mesh;
    using Key = std::tuple<std::uint32_t, float, float, float>;
    struct Hash {
      std::size_t operator()(const Key& k) const {
        auto h = std::hash<std::uint32_t>{}(std::get<0>(k));
        for (float x : {std::get<1>(k), std::get<2>(k), std::get<3>(k)}) h = h * 1000003u ^ std::hash<float>{}(x);
        return h;
      }
    };
    std::unordered_map<Key, std::uint32_t, Hash> vertexOf;
    m.triangles.reserve(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      glm::uvec3 out;
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t corner = c.triangles[kept[t]][k];
        const glm::vec3 n(unitVector(glm::dvec3(c.normals[corner])));
        const auto [it, inserted] =
            vertexOf.try_emplace(Key{triangles[t][k], n.x, n.y, n.z}, static_cast<std::uint32_t>(m.positions.size()));
        if (inserted) {
          m.positions.push_back(welded[triangles[t][k]]);
          m.normals.push_back(n);
        }
        out[k] = it->second;
      }
      m.triangles.push_back(out);
    }
  } else {
    result.mesh = smoothNormals(welded, triangles, options.creaseAngleDeg);
  }
  result.topology = analyzeTopology(result.mesh);
  result.mesh.closed = result.topology.closed();
  return result;
}

}  // namespace valo::scene
