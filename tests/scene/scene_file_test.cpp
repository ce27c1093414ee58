// Scene files: every data/ scene loads, and each class of error names the file, the line and the
// key path. Lines are checked against where the key really is in the text.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scene/error.hpp"
#include "scene/scene_file.hpp"
#include "tests/scratch.hpp"

namespace valo::scene {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const DataPath kDataPath({VALO_SHARED_MESHES});

TEST(SceneFile, EveryDataSceneLoads) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(VALO_DATA_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    try {
      const Scene s = loadScene(entry.path(), kDataPath);
      EXPECT_FALSE(s.objects.empty()) << entry.path();
      EXPECT_FALSE(s.lights.empty()) << entry.path();
    } catch (const InputError& e) {
      ADD_FAILURE() << e.what();
    }
  }
  EXPECT_GE(count, 4);
}

TEST(SceneFile, ParsesEveryField) {
  const Scene s = loadScene(fs::path(VALO_DATA_DIR) / "scenes" / "multi-object.json", kDataPath);
  EXPECT_EQ(s.lightingModel, LightingModel::BlinnPhong);
  EXPECT_EQ(s.camera.width, 960);
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_EQ(std::get<PointLight>(s.lights[3]).attenuation, glm::dvec3(1, 0.1, 0.05));
  EXPECT_NEAR(glm::length(std::get<DirectionalLight>(s.lights[0]).direction), 1, 1e-15);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(std::get<IcosphereTessellation>(s.objects[2].tessellation).subdivisions, 3);
  EXPECT_EQ(s.objects[2].material.ka, glm::dvec3(0.05, 0.1, 0.35));
  EXPECT_EQ(s.objects[1].material.ka, s.objects[1].material.kd) << "k_a defaults to k_d";
  EXPECT_EQ(std::get<Torus>(s.objects[3].shape).minorRadius, 0.28);
}

// A valid scene, as JSON, for each test to break in one place.
json baseScene() {
  return json::parse(R"({
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y_deg": 40, "width": 64, "height": 48},
    "lights": [{"type": "directional", "direction": [-1, -1, -1], "intensity": [1, 1, 1]}],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius": 1},
                 "material": {"kd": [0.8, 0.2, 0.2], "ks": [0.5, 0.5, 0.5], "shininess": 40}}]
  })");
}

// The message for `text`, which must fail; and the line of the first occurrence of `needle`.
struct Failure {
  std::string message;
  int lineOfNeedle;
};
Failure failWith(const std::string& text, const std::string& needle = "") {
  int line = 0;
  if (!needle.empty()) {
    const auto at = text.find(needle);
    if (at != std::string::npos) line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  }
  try {
    parseScene(text, "scenes/x.json", kDataPath);
  } catch (const InputError& e) {
    return {e.what(), line};
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {"", line};
}

// Breaks the base scene with `edit` and expects "scenes/x.json:LINE: PATH: MESSAGE", with LINE the
// line where `needle` (the offending key or value) is.
void expectError(const std::function<void(json&)>& edit, const std::string& expected, const std::string& needle) {
  json j = baseScene();
  edit(j);
  const std::string text = j.dump(2);
  const Failure f = failWith(text, needle);
  ASSERT_GT(f.lineOfNeedle, 0) << "needle " << needle << " not in the text";
  EXPECT_EQ(f.message, "scenes/x.json:" + std::to_string(f.lineOfNeedle) + ": " + expected) << text;
}

TEST(SceneFile, MalformedJsonGivesLineAndColumn) {
  const Failure f = failWith("{\n  \"camera\": {\n    \"width\": 64,\n  }\n}\n");
  EXPECT_EQ(f.message.find("scenes/x.json: parse error at line 4, column 3"), 0u) << f.message;
}

TEST(SceneFile, UnknownKey) {
  expectError([](json& j) { j["objects"][0]["material"]["kd2"] = 1; },
              "objects[0].material.kd2: unknown key (expected one of: kd, ks, ka, shininess, colour)", "\"kd2\"");
}

TEST(SceneFile, ThesisVariantsShadingAndColourForm) {
  json j = baseScene();
  j["variants"] = {
      {"flat_normal", "provoking-vertex"}, {"vertex_normals", "face-average"}, {"phong_normal", "interpolated"}};
  j["objects"][0]["shading"] = "gouraud";
  j["objects"][0]["material"] = {{"colour", {0.5, 0.25, 1}}, {"kd", 0.8}, {"ks", 0.4}, {"ka", 0.2}};
  const Scene s = parseScene(j.dump(2), "scenes/x.json", kDataPath);
  EXPECT_EQ(s.variants.flatNormal, FlatNormal::Provoking);
  EXPECT_EQ(s.variants.phongNormal, PhongNormal::Interpolated);
  EXPECT_EQ(s.objects[0].vertexNormals, VertexNormals::FaceAverage) << "the scene's variant reaches every object";
  EXPECT_EQ(s.objects[0].shading, Technique::Gouraud);
  // The thesis' I·c: each scalar coefficient times the colour, the highlight's included.
  EXPECT_EQ(s.objects[0].material.kd, glm::dvec3(0.4, 0.2, 0.8));
  EXPECT_EQ(s.objects[0].material.ks, glm::dvec3(0.2, 0.1, 0.4));
  EXPECT_EQ(s.objects[0].material.ka, glm::dvec3(0.1, 0.05, 0.2));
  const Scene plain = parseScene(baseScene().dump(2), "scenes/x.json", kDataPath);
  EXPECT_EQ(plain.variants, Variants{}) << "valo's definitions by default";
  EXPECT_EQ(plain.objects[0].shading, Technique::Phong);
}

TEST(SceneFile, BadVariantShadingOrColourFormNamesTheKey) {
  expectError(
      [](json& j) {
        j["variants"] = {{"phong_normal", "unit"}};
      },
      "variants.phong_normal: must be one of renormalized, interpolated (got \"unit\")", "\"phong_normal\"");
  expectError(
      [](json& j) {
        j["variants"] = {{"flat", "face"}};
      },
      "variants.flat: unknown key (expected one of: flat_normal, vertex_normals, phong_normal)", "\"flat\"");
  expectError([](json& j) { j["objects"][0]["shading"] = "unlit"; },
              "objects[0].shading: must be one of flat, gouraud, phong (got \"unlit\")", "\"shading\"");
  expectError(
      [](json& j) {
        j["objects"][0]["material"]["colour"] = {1, 1, 1};
      },
      "objects[0].material.kd: must be a number with \"colour\" (the thesis' I·c form)", "\"kd\"");
}

TEST(SceneFile, WrongType) {
  expectError([](json& j) { j["camera"]["width"] = "wide"; }, "camera.width: must be an integer (got string)",
              "\"width\"");
  expectError(
      [](json& j) {
        j["objects"][0]["material"]["kd"] = {1, 2};
      },
      "objects[0].material.kd: must be an array of 3 numbers (got 2 elements)", "\"kd\"");
}

TEST(SceneFile, MissingRequiredField) {
  expectError([](json& j) { j["camera"].erase("target"); }, "camera: missing required key \"target\"", "\"camera\"");
  expectError([](json& j) { j["objects"][0]["shape"].erase("radius"); },
              "objects[0].shape: missing required key \"radius\"", "\"shape\"");
}

TEST(SceneFile, NonFiniteNumber) {
  // JSON has no NaN or Infinity; an overflowing literal is the way to write one.
  std::string text = baseScene().dump(2);
  text.replace(text.find("40,"), 2, "1e999");
  const Failure f = failWith(text, "1e999");
  EXPECT_EQ(f.message, "scenes/x.json:" + std::to_string(f.lineOfNeedle) + ": number out of range: 1e999");
}

TEST(SceneFile, NegativeCoefficient) {
  expectError([](json& j) { j["objects"][0]["material"]["kd"][1] = -0.2; },
              "objects[0].material.kd[1]: must be >= 0 (got -0.2)", "-0.2");
  expectError([](json& j) { j["lights"][0]["intensity"][0] = -1.5; }, "lights[0].intensity[0]: must be >= 0 (got -1.5)",
              "-1.5");
}

TEST(SceneFile, ShininessMustBePositive) {
  expectError([](json& j) { j["objects"][0]["material"]["shininess"] = -3; },
              "objects[0].material.shininess: must be > 0 (got -3)", "\"shininess\"");
  expectError([](json& j) { j["objects"][0]["material"]["shininess"] = 0; },
              "objects[0].material.shininess: must be > 0 (got 0)", "\"shininess\"");
}

TEST(SceneFile, ZeroLengthDirection) {
  expectError(
      [](json& j) {
        j["lights"][0]["direction"] = {0, 0, 0};
      },
      "lights[0].direction: must not be [0, 0, 0]: a direction needs a non-zero component", "\"direction\"");
}

TEST(SceneFile, DirectionsOfAnyFiniteMagnitudeKeepTheirDirection) {
  // |v|² overflows double above ~1.3e154 and underflows below ~1e-162: glm::normalize made these
  // zero (a light that lit nothing, a plane without a normal) or called them parallel/zero.
  // Each must give the unit vector of its small-magnitude twin.
  json j = baseScene();
  j["camera"]["up"] = {0, 1e300, 0};
  j["lights"] = {{{"type", "directional"}, {"direction", {-1e154, -1e154, -1.5e154}}, {"intensity", {1, 1, 1}}},
                 {{"type", "directional"}, {"direction", {1e-320, 0, 0}}, {"intensity", {1, 1, 1}}}};
  j["objects"].push_back({{"name", "floor"},
                          {"shape", {{"type", "plane"}, {"normal", {0, 0, 1e300}}, {"size", 2}}},
                          {"material", {{"kd", {1, 1, 1}}}}});
  j["objects"].push_back(
      {{"name", "ring"},
       {"shape", {{"type", "torus"}, {"axis", {0, 1e300, 1e300}}, {"major_radius", 1}, {"minor_radius", 0.2}}},
       {"material", {{"kd", {1, 1, 1}}}}});
  const Scene s = parseScene(j.dump(), "scenes/x.json", kDataPath);
  const auto expectUnit = [](const glm::dvec3& got, const glm::dvec3& twin, const char* what) {
    const glm::dvec3 want = twin / std::sqrt(glm::dot(twin, twin));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 1e-15) << what << " component " << i;
  };
  expectUnit(s.camera.up, {0, 1, 0}, "camera.up");
  expectUnit(std::get<DirectionalLight>(s.lights[0]).direction, {-1, -1, -1.5}, "lights[0].direction");
  expectUnit(std::get<DirectionalLight>(s.lights[1]).direction, {1, 0, 0}, "lights[1].direction");
  expectUnit(std::get<Plane>(s.objects[1].shape).normal, {0, 0, 1}, "plane normal");
  expectUnit(std::get<Torus>(s.objects[2].shape).axis, {0, 1, 1}, "torus axis");
  const Camera::Frame f = s.camera.frame();
  expectUnit(f.up, {0, 1, 0}, "camera frame up");
}

TEST(SceneFile, AWholeNumberWrittenWithADecimalPointIsAnInteger) {
  json j = baseScene();
  j["camera"]["width"] = 64.0;
  const std::string text = j.dump();
  ASSERT_NE(text.find("\"width\":64.0"), std::string::npos) << text;
  EXPECT_EQ(parseScene(text, "scenes/x.json", kDataPath).camera.width, 64) << text;
  expectError([](json& s) { s["camera"]["width"] = 64.5; }, "camera.width: must be an integer (got 64.5)", "\"width\"");
}

TEST(SceneFile, ImageSizeOutOfRange) {
  expectError([](json& j) { j["camera"]["width"] = 0; }, "camera.width: must be in 1..16384 (got 0)", "\"width\"");
  expectError([](json& j) { j["camera"]["height"] = 20000; }, "camera.height: must be in 1..16384 (got 20000)",
              "\"height\"");
}

TEST(SceneFile, FieldOfViewOutOfRange) {
  expectError([](json& j) { j["camera"]["fov_y_deg"] = 180; }, "camera.fov_y_deg: must be in (0, 180) (got 180)",
              "\"fov_y_deg\"");
  expectError([](json& j) { j["camera"]["fov_y_deg"] = 0; }, "camera.fov_y_deg: must be in (0, 180) (got 0)",
              "\"fov_y_deg\"");
}

TEST(SceneFile, OtherOutOfRangeValues) {
  expectError([](json& j) { j["camera"]["far"] = 0.01; }, "camera.far: must be > near (0.1) (got 0.01)", "\"far\"");
  expectError([](json& j) { j["lighting_model"] = "gouraud"; },
              "lighting_model: must be one of phong, blinn-phong (got \"gouraud\")", "\"lighting_model\"");
  expectError(
      [](json& j) {
        j["objects"][0]["tessellation"] = {{"segments", 2}};
      },
      "objects[0].tessellation.segments: must be in 3..65536 (got 2)", "\"segments\"");
  expectError(
      [](json& j) {
        j["objects"][0]["transform"] = {{"scale", -1}};
      },
      "objects[0].transform.scale: must be > 0 (got -1)", "\"scale\"");
  expectError([](json& j) { j["objects"].push_back(j["objects"][0]); },
              "objects[1].name: duplicate object name \"ball\"",
              "\"name\": \"ball\",\n      \"shape\": {\n        \"radius\": 1,\n        \"type\": \"sphere\"\n      "
              "}\n    }\n  ]");
}

TEST(SceneFile, MissingMeshFileNamesThePathAndWhereItLooked) {
  json j = baseScene();
  j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "nope.obj"}};
  const Failure f = failWith(j.dump(2), "\"path\"");
  EXPECT_EQ(f.message.find("scenes/x.json:" + std::to_string(f.lineOfNeedle) +
                           ": objects[0].shape.path: mesh file \"nope.obj\" not found (searched: scenes, "),
            0u)
      << f.message;
}

TEST(SceneFile, BrokenMeshFileIsNamed) {
  const fs::path mesh = test::scratchPath("broken.obj");
  std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 0 inf 0\nf 1 2 3\n";
  json j = baseScene();
  j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", mesh.string()}};
  EXPECT_EQ(failWith(j.dump(2)).message.find(mesh.string() + ": vertex 2 has a non-finite coordinate"), 0u);
}

TEST(SceneFile, MeshesResolveThroughTheDataPathAndAreSharedBetweenObjects) {
  json j = baseScene();
  j["objects"][0]["shape"] = {{"type", "mesh"}, {"path", "cube.obj"}};
  j["objects"].push_back(j["objects"][0]);
  j["objects"][1]["name"] = "second";
  const Scene s = parseScene(j.dump(), "scenes/x.json", kDataPath);
  const auto& a = std::get<MeshShape>(s.objects[0].shape);
  const auto& b = std::get<MeshShape>(s.objects[1].shape);
  EXPECT_TRUE(fs::equivalent(a.resolvedPath, fs::path(VALO_SHARED_MESHES) / "cube.obj")) << a.resolvedPath;
  EXPECT_EQ(a.mesh.get(), b.mesh.get()) << "one import for both objects";
}

}  // namespace
}  // namespace valo::scene
