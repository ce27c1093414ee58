// valo export against independent computations: the glTF's buffers read back by hand (not by
// tinygltf) and compared with the meshes the rasterizer draws, the sphere's vertices against its
// equation, the camera's matrices recomputed from position/target/up/fov, the lights' glTF form
// against the scene's, and the round trip through valo's own (Assimp) importer.
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/export/scene_export.hpp"
#include "reference/reference.hpp"
#include "scene/scene_file.hpp"
#include "tests/scratch.hpp"

namespace valo {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

json readJson(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

std::vector<unsigned char> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// An accessor's elements, read by its bufferView's offset and length (glTF 2.0, 3.6.2).
template <class T>
std::vector<T> elements(const json& gltf, const std::vector<unsigned char>& bin, int accessor) {
  const json& a = gltf["accessors"][accessor];
  const json& v = gltf["bufferViews"][a["bufferView"].get<int>()];
  const std::size_t offset = v.value("byteOffset", 0), length = v["byteLength"];
  EXPECT_LE(offset + length, bin.size());
  std::vector<T> out(length / sizeof(T));
  std::memcpy(out.data(), bin.data() + offset, out.size() * sizeof(T));
  return out;
}

exporter::ExportOptions exportOptions(int segments, int width = 0, int height = 0) {
  exporter::ExportOptions o;
  o.segments = segments, o.width = width, o.height = height;
  return o;
}

scene::Scene sceneFromText(const std::string& text, const std::string& name) {
  const fs::path file = test::scratchRoot() / (name + ".json");
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return scene::loadScene(file, scene::DataPath({VALO_SHARED_MESHES}));
}

const std::string kMixed = R"({
  "camera": {"position": [1.5, 2, 5], "target": [0, 0.3, 0], "up": [0.1, 1, 0], "fov_y_deg": 45,
             "width": 160, "height": 120, "near": 0.5, "far": 50},
  "lighting_model": "blinn-phong", "ambient": [0.05, 0.05, 0.06],
  "lights": [{"type": "directional", "direction": [-1, -2, -1], "intensity": [0.9, 0.8, 0.4]},
             {"type": "point", "position": [2, 3, 2], "intensity": [2, 1.5, 1], "attenuation": [1, 0.1, 0.02]}],
  "objects": [
    {"name": "ball", "shape": {"type": "sphere", "center": [0.2, 0.5, -0.3], "radius": 0.7},
     "transform": {"translate": [0.1, 0, 0]}, "tessellation": {"segments": 24, "rings": 12},
     "material": {"kd": [0.7, 0.3, 0.2], "ks": [0.4, 0.4, 0.4], "shininess": 30}},
    {"name": "ring", "shape": {"type": "torus", "major_radius": 0.8, "minor_radius": 0.2},
     "transform": {"translate": [-1.2, 0.2, 0], "rotate_deg": [30, 0, 10]},
     "material": {"kd": [0.7, 0.3, 0.2], "ks": [0.4, 0.4, 0.4], "shininess": 30}},
    {"name": "floor", "shape": {"type": "plane", "center": [0, -0.5, 0], "size": 6},
     "tessellation": {"segments": 4}, "material": {"kd": [0.7, 0.3, 0.2], "ks": [0.4, 0.4, 0.4], "shininess": 30}}
  ]})";

TEST(Export, MeshesAreExactlyWhatTheRasterizerDraws) {
  const scene::Scene world = sceneFromText(kMixed, "mixed");
  const fs::path dir = test::scratchRoot() / "export-mixed";
  const auto files = exporter::exportScene(world, dir);
  const scene::Scene s = scene::sceneForFrame(world, 0, 0);  // what the rasterizer draws
  const json gltf = readJson(files.gltf);
  const std::vector<unsigned char> bin = readBytes(files.bin);
  ASSERT_EQ(gltf["asset"]["version"], "2.0");
  ASSERT_EQ(gltf["buffers"][0]["uri"], "scene.bin");
  ASSERT_EQ(gltf["buffers"][0]["byteLength"], bin.size());
  ASSERT_EQ(gltf["meshes"].size(), s.objects.size());
  for (std::size_t o = 0; o < s.objects.size(); ++o) {
    const scene::Mesh mesh = scene::objectMesh(s.objects[o]);
    const json& prim = gltf["meshes"][o]["primitives"][0];
    EXPECT_EQ(gltf["meshes"][o]["name"], s.objects[o].name);
    const auto positions = elements<float>(gltf, bin, prim["attributes"]["POSITION"]);
    const auto normals = elements<float>(gltf, bin, prim["attributes"]["NORMAL"]);
    const auto indices = elements<std::uint32_t>(gltf, bin, prim["indices"]);
    ASSERT_EQ(positions.size(), 3 * mesh.positions.size()) << s.objects[o].name;
    ASSERT_EQ(indices.size(), 3 * mesh.triangles.size()) << s.objects[o].name;
    EXPECT_EQ(0, std::memcmp(positions.data(), mesh.positions.data(), positions.size() * 4)) << s.objects[o].name;
    EXPECT_EQ(0, std::memcmp(normals.data(), mesh.normals.data(), normals.size() * 4)) << s.objects[o].name;
    EXPECT_EQ(0, std::memcmp(indices.data(), mesh.triangles.data(), indices.size() * 4)) << s.objects[o].name;
    // Each node is the identity: the positions are in render space.
    const json& node = gltf["nodes"][o];
    EXPECT_EQ(node["mesh"], o);
    EXPECT_FALSE(node.contains("matrix") || node.contains("translation") || node.contains("rotation"));
    const json& m = gltf["materials"][prim["material"].get<int>()]["extras"]["valo"];
    EXPECT_EQ(m["shininess"], 30.0);
    EXPECT_EQ(m["ks"], json({0.4, 0.4, 0.4}));
  }
  EXPECT_EQ(gltf["scenes"][0]["extras"]["valo"]["lighting_model"], "blinn-phong");
  EXPECT_EQ(gltf["scenes"][0]["extras"]["valo"]["ambient"], json({0.05, 0.05, 0.06}));
  EXPECT_EQ(gltf["scenes"][0]["extras"]["valo"]["origin"], json({1.5, 2, 5}));
}

TEST(Export, SphereVerticesLieOnTheSphereWithItsNormals) {
  const scene::Scene s = sceneFromText(kMixed, "mixed");
  const fs::path dir = test::scratchRoot() / "export-sphere";
  const auto files = exporter::exportScene(s, dir, exportOptions(40));
  const json gltf = readJson(files.gltf);
  const std::vector<unsigned char> bin = readBytes(files.bin);
  const json& prim = gltf["meshes"][0]["primitives"][0];
  const auto p = elements<float>(gltf, bin, prim["attributes"]["POSITION"]);
  const auto n = elements<float>(gltf, bin, prim["attributes"]["NORMAL"]);
  EXPECT_EQ(elements<std::uint32_t>(gltf, bin, prim["indices"]).size(), 3u * 40 * 20 * 2 - 3 * 2 * 40);
  // The sphere's centre, translated by 0.1 along x, in render space (the eye at the origin).
  const glm::dvec3 center = glm::dvec3(0.3, 0.5, -0.3) - glm::dvec3(1.5, 2, 5);
  const double r = 0.7;
  double worstRadius = 0, worstNormal = 0;
  for (std::size_t v = 0; v < p.size(); v += 3) {
    const glm::dvec3 d = glm::dvec3(p[v], p[v + 1], p[v + 2]) - center;
    worstRadius = std::max(worstRadius, std::abs(glm::length(d) - r));
    worstNormal = std::max(worstNormal, glm::length(glm::dvec3(n[v], n[v + 1], n[v + 2]) - d / glm::length(d)));
  }
  EXPECT_LT(worstRadius, 1e-6 * r) << "a vertex off the sphere by " << worstRadius;
  EXPECT_LT(worstNormal, 1e-6) << "a normal off the radial direction by " << worstNormal;
}

// gluLookAt and gluPerspective written out (OpenGL 2.1 reference pages), not Camera's code.
TEST(Export, CameraMatricesAreGluLookAtAndGluPerspective) {
  const scene::Scene s = sceneFromText(kMixed, "mixed");
  const fs::path dir = test::scratchRoot() / "export-camera";
  const auto files = exporter::exportScene(s, dir, exportOptions(0, 320, 200));
  const json cam = readJson(files.camera);
  EXPECT_EQ(cam["width"], 320);
  EXPECT_EQ(cam["height"], 200);
  // In render space: the eye at the origin.
  const glm::dvec3 origin(1.5, 2, 5), eye(0), target = glm::dvec3(0, 0.3, 0) - origin, up(0.1, 1, 0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(cam["origin"][k].get<double>(), origin[k]);
  const glm::dvec3 f = glm::normalize(target - eye), side = glm::normalize(glm::cross(f, up)), u = glm::cross(side, f);
  double view[16] = {side.x, u.x, -f.x, 0, side.y, u.y, -f.y, 0, side.z, u.z, -f.z, 0, 0, 0, 0, 1};
  view[12] = -glm::dot(side, eye), view[13] = -glm::dot(u, eye), view[14] = glm::dot(f, eye);
  const double cot = 1 / std::tan(45.0 * M_PI / 360), aspect = 320.0 / 200, zn = 0.5, zf = 50;
  const double proj[16] = {
      cot / aspect, 0, 0, 0, 0, cot, 0, 0, 0, 0, (zf + zn) / (zn - zf), -1, 0, 0, 2 * zf * zn / (zn - zf), 0};
  for (int i = 0; i < 16; ++i) {
    EXPECT_NEAR(cam["view"][i].get<double>(), view[i], 1e-12) << "view[" << i << "]";
    EXPECT_NEAR(cam["projection"][i].get<double>(), proj[i], 1e-12) << "projection[" << i << "]";
    double clip = 0;  // clip_from_world = projection * view, column-major
    for (int k = 0; k < 4; ++k) clip += proj[4 * k + i % 4] * view[4 * (i / 4) + k];
    EXPECT_NEAR(cam["clip_from_world"][i].get<double>(), clip, 1e-12) << "clip_from_world[" << i << "]";
  }
  // The glTF camera node: world-from-view, so its translation is the eye and its -Z the view direction.
  const json gltf = readJson(files.gltf);
  const json& c = gltf["cameras"][0]["perspective"];
  EXPECT_NEAR(c["yfov"].get<double>(), 45.0 * M_PI / 180, 1e-15);
  EXPECT_NEAR(c["aspectRatio"].get<double>(), aspect, 1e-15);
  EXPECT_EQ(c["znear"], zn);
  EXPECT_EQ(c["zfar"], zf);
  for (const json& node : gltf["nodes"])
    if (node.contains("camera")) {
      const json& m = node["matrix"];
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(m[12 + k].get<double>(), eye[k], 1e-12);
        EXPECT_NEAR(-m[8 + k].get<double>(), f[k], 1e-12);
        EXPECT_NEAR(m[4 + k].get<double>(), u[k], 1e-12);
      }
    }
}

TEST(Export, LightsAreKhrLightsPunctualWithColourTimesIntensity) {
  const scene::Scene s = sceneFromText(kMixed, "mixed");
  const auto files = exporter::exportScene(s, test::scratchRoot() / "export-lights");
  const json gltf = readJson(files.gltf);
  const json& lights = gltf["extensions"]["KHR_lights_punctual"]["lights"];
  ASSERT_EQ(lights.size(), 2u);
  EXPECT_NE(std::find(gltf["extensionsUsed"].begin(), gltf["extensionsUsed"].end(), "KHR_lights_punctual"),
            gltf["extensionsUsed"].end());
  const glm::dvec3 expected[2] = {{0.9, 0.8, 0.4}, {2, 1.5, 1}};
  for (int l = 0; l < 2; ++l)
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(lights[l]["color"][k].get<double>() * lights[l]["intensity"].get<double>(), expected[l][k], 1e-15);
      EXPECT_LE(lights[l]["color"][k].get<double>(), 1.0);
    }
  EXPECT_EQ(lights[0]["type"], "directional");
  EXPECT_EQ(lights[1]["type"], "point");
  EXPECT_EQ(lights[1]["extras"]["valo"]["attenuation"], json({1, 0.1, 0.02}));
  const glm::dvec3 dir = glm::normalize(glm::dvec3(-1, -2, -1));
  for (const json& node : gltf["nodes"]) {
    if (!node.contains("extensions")) continue;
    const int l = node["extensions"]["KHR_lights_punctual"]["light"];
    if (l == 0)  // a directional light shines down its node's -Z
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(-node["matrix"][8 + k].get<double>(), dir[k], 1e-12);
    else
      EXPECT_EQ(node["translation"], json({2 - 1.5, 3 - 2, 2 - 5}));
  }
}

// The exported glTF read back by valo's importer (Assimp, not tinygltf) as one mesh object, with
// the camera and lights in the glTF's render space, renders the reference the original renders
// for its tessellated surfaces (every object shares the material, so one mesh object can stand
// for all).
TEST(Export, RoundTripThroughTheImporterRendersTheSameReference) {
  const scene::Scene original = sceneFromText(kMixed, "mixed");
  const fs::path dir = test::scratchRoot() / "export-roundtrip";
  exporter::exportScene(original, dir, exportOptions(32));
  const std::string text = fmt::format(
      R"({{"camera": {{"position": [0, 0, 0], "target": [-1.5, -1.7, -5], "up": [0.1, 1, 0], "fov_y_deg": 45,
                     "width": 160, "height": 120, "near": 0.5, "far": 50}},
          "lighting_model": "blinn-phong", "ambient": [0.05, 0.05, 0.06],
          "lights": [{{"type": "directional", "direction": [-1, -2, -1], "intensity": [0.9, 0.8, 0.4]}},
                     {{"type": "point", "position": [0.5, 1, -3], "intensity": [2, 1.5, 1], "attenuation": [1, 0.1, 0.02]}}],
          "objects": [{{"name": "all", "shape": {{"type": "mesh", "path": "{}", "normals": "file"}},
                       "material": {{"kd": [0.7, 0.3, 0.2], "ks": [0.4, 0.4, 0.4], "shininess": 30}}}}]}})",
      (dir / "scene.gltf").string());
  const scene::Scene back = sceneFromText(text, "roundtrip");
  for (const reference::Surface surface : {reference::Surface::Flat, reference::Surface::Phong}) {
    reference::ReferenceOptions a, b;
    a.surface = b.surface = surface;
    a.segments = 32;
    const scene::Image x = reference::renderReference(scene::sceneForFrame(original, 0, 0), a).image;
    const scene::Image y = reference::renderReference(scene::sceneForFrame(back, 0, 0), b).image;
    ASSERT_EQ(x.width(), y.width());
    const int alpha = x.channel("A");
    // Interior: covered, with every neighbour covered, in both.
    const auto interior = [&](int i, int j) {
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di)
          if (x.at(i + di, j + dj, alpha) != 1 || y.at(i + di, j + dj, alpha) != 1) return false;
      return true;
    };
    int compared = 0;
    double worst = 0;
    for (int j = 1; j + 1 < x.height(); ++j)
      for (int i = 1; i + 1 < x.width(); ++i)
        if (interior(i, j)) {
          ++compared;
          for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::abs(x.at(i, j, c) - y.at(i, j, c))));
        }
    EXPECT_GT(compared, 5000) << reference::surfaceName(surface);
    EXPECT_LE(worst, 1e-6) << reference::surfaceName(surface) << ": interior pixels differ by up to " << worst;
  }
}

}  // namespace
}  // namespace valo
