#include "app/export/scene_export.hpp"

#include <unistd.h>

#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <tiny_gltf.h>

#include "scene/atomic_file.hpp"
#include "scene/error.hpp"

namespace valo::exporter {
namespace fs = std::filesystem;
namespace {

// glTF 2.0 enumerations (glTF 2.0 specification, 3.6.2 "Accessors" and 3.7.2 "Meshes").
constexpr int kFloat = TINYGLTF_COMPONENT_TYPE_FLOAT, kUnsignedInt = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
constexpr int kArrayBuffer = TINYGLTF_TARGET_ARRAY_BUFFER, kElementArrayBuffer = TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER;

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::vector<double> columns(const glm::dmat4& m) {
  std::vector<double> out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
  return out;
}

// extras are tinygltf::Value trees; valo builds them as JSON.
tinygltf::Value toValue(const nlohmann::json& j) {
  if (j.is_object()) {
    tinygltf::Value::Object o;
    for (const auto& [k, v] : j.items()) o.emplace(k, toValue(v));
    return tinygltf::Value(std::move(o));
  }
  if (j.is_array()) {
    tinygltf::Value::Array a;
    for (const auto& v : j) a.push_back(toValue(v));
    return tinygltf::Value(std::move(a));
  }
  if (j.is_boolean()) return tinygltf::Value(j.get<bool>());
  if (j.is_string()) return tinygltf::Value(j.get<std::string>());
  if (j.is_number_integer()) return tinygltf::Value(j.get<int>());
  return tinygltf::Value(j.get<double>());
}

tinygltf::Value valoExtras(const nlohmann::json& j) { return toValue(nlohmann::json{{"valo", j}}); }

// The glTF builder: one buffer, a view and an accessor per attribute.
class Builder {
 public:
  explicit Builder(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  template <class T>
  int accessor(const std::vector<T>& items, int componentType, int type, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = items.size() * sizeof(T);
    view.target = target;
    data.resize(data.size() + view.byteLength);
    if (!items.empty()) std::memcpy(data.data() + view.byteOffset, items.data(), view.byteLength);
    model_.bufferViews.push_back(view);

    tinygltf::Accessor a;
    a.bufferView = int(model_.bufferViews.size() - 1);
    a.componentType = componentType;
    a.type = type;
    a.count = items.size() * (type == TINYGLTF_TYPE_SCALAR ? 3 : 1);  // indices: three per triangle
    model_.accessors.push_back(a);
    return int(model_.accessors.size() - 1);
  }

  int node(tinygltf::Node n) {
    model_.nodes.push_back(std::move(n));
    return int(model_.nodes.size() - 1);
  }

 private:
  tinygltf::Model& model_;
};

tinygltf::Material material(const scene::Object& object) {
  const scene::Material& m = object.material;
  tinygltf::Material out;
  out.name = object.name;
  // glTF's metallic-roughness model cannot hold Phong's: the base colour is k_d (clamped to
  // glTF's [0, 1]) and the roughness Walter et al.'s alpha = sqrt(2 / (n + 2)) for the Phong exponent
  // ("Microfacet Models for Refraction", EGSR 2007, eq. 33: roughness = sqrt(alpha)), for viewers
  // only; the exact coefficients are in extras.valo.
  out.pbrMetallicRoughness.baseColorFactor = {std::min(m.kd.r, 1.0), std::min(m.kd.g, 1.0), std::min(m.kd.b, 1.0), 1.0};
  out.pbrMetallicRoughness.metallicFactor = 0;
  out.pbrMetallicRoughness.roughnessFactor = std::pow(2 / (m.shininess + 2), 0.25);
  out.doubleSided = object.visibility.cull == scene::CullMode::None;
  out.extras = valoExtras({{"ka", vec(m.ka)},
                           {"kd", vec(m.kd)},
                           {"ks", vec(m.ks)},
                           {"shininess", m.shininess},
                           {"cull", scene::cullModeName(object.visibility.cull)},
                           {"two_sided", object.visibility.twoSided},
                           {"shading", scene::nameOf(scene::kObjectShadingNames, object.shading)}});
  return out;
}

// A rigid transform whose -Z axis points along `direction` (a glTF directional light shines
// down its node's -Z: KHR_lights_punctual, "Directional").
std::vector<double> facing(const glm::dvec3& direction) {
  const glm::dvec3 z = -glm::normalize(direction);
  const glm::dvec3 a = std::abs(z.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
  const glm::dvec3 x = glm::normalize(glm::cross(a, z)), y = glm::cross(z, x);
  return columns(glm::dmat4(glm::dvec4(x, 0), glm::dvec4(y, 0), glm::dvec4(z, 0), glm::dvec4(0, 0, 0, 1)));
}

// KHR_lights_punctual colours are in [0, 1] with a scalar intensity: colour x intensity is
// valo's RGB intensity.
void setIntensity(tinygltf::Light& light, const glm::dvec3& rgb) {
  const double peak = std::max({rgb.r, rgb.g, rgb.b});
  light.intensity = peak;
  light.color = peak > 0 ? std::vector<double>{rgb.r / peak, rgb.g / peak, rgb.b / peak} : std::vector<double>{0, 0, 0};
}

void addLight(tinygltf::Model& model, Builder& b, std::vector<int>& roots, const scene::Light& light, int index) {
  tinygltf::Light out;
  tinygltf::Node node;
  out.name = node.name = fmt::format("light{}", index);
  if (const auto* d = std::get_if<scene::DirectionalLight>(&light)) {
    out.type = "directional";
    setIntensity(out, d->intensity);
    node.matrix = facing(d->direction);
    out.extras =
        valoExtras({{"type", "directional"}, {"direction", vec(d->direction)}, {"intensity", vec(d->intensity)}});
  } else {
    const auto& p = std::get<scene::PointLight>(light);
    out.type = "point";
    setIntensity(out, p.intensity);
    node.translation = {p.position.x, p.position.y, p.position.z};
    out.extras = valoExtras({{"type", "point"},
                             {"position", vec(p.position)},
                             {"intensity", vec(p.intensity)},
                             {"attenuation", vec(p.attenuation)}});
  }
  model.lights.push_back(out);
  tinygltf::Value::Object ref{{"light", tinygltf::Value(int(model.lights.size() - 1))}};
  node.extensions.emplace("KHR_lights_punctual", tinygltf::Value(std::move(ref)));
  roots.push_back(b.node(std::move(node)));
}

tinygltf::Model buildModel(const scene::Scene& s, int segments, const glm::dvec3& origin) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = std::string("valo ") + VALO_VERSION;
  Builder b(model);
  std::vector<int> roots;

  for (const scene::Object& object : s.objects) {
    const scene::Mesh mesh = scene::objectMesh(object, segments);
    tinygltf::Primitive prim;
    const int position = b.accessor(mesh.positions, kFloat, TINYGLTF_TYPE_VEC3, kArrayBuffer);
    const scene::Bounds box = mesh.bounds();
    // glTF requires POSITION's bounds (3.7.2.1); they are the float positions' own extremes.
    model.accessors[position].minValues = {box.min.x, box.min.y, box.min.z};
    model.accessors[position].maxValues = {box.max.x, box.max.y, box.max.z};
    prim.attributes["POSITION"] = position;
    prim.attributes["NORMAL"] = b.accessor(mesh.normals, kFloat, TINYGLTF_TYPE_VEC3, kArrayBuffer);
    prim.indices = b.accessor(mesh.triangles, kUnsignedInt, TINYGLTF_TYPE_SCALAR, kElementArrayBuffer);
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    model.materials.push_back(material(object));
    prim.material = int(model.materials.size() - 1);
    tinygltf::Mesh m;
    m.name = object.name;
    m.primitives.push_back(prim);
    model.meshes.push_back(m);
    tinygltf::Node node;
    node.name = object.name;
    node.mesh = int(model.meshes.size() - 1);
    roots.push_back(b.node(std::move(node)));
  }

  const scene::Camera& c = s.camera;
  tinygltf::Camera camera;
  camera.name = "camera";
  camera.type = "perspective";
  camera.perspective.yfov = glm::radians(c.fovYDeg);
  camera.perspective.aspectRatio = c.aspect();
  camera.perspective.znear = c.near;
  camera.perspective.zfar = c.far;
  camera.extras = valoExtras({{"position", vec(c.position)},
                              {"target", vec(c.target)},
                              {"up", vec(c.up)},
                              {"fov_y_deg", c.fovYDeg},
                              {"width", c.width},
                              {"height", c.height}});
  model.cameras.push_back(camera);
  tinygltf::Node cameraNode;
  cameraNode.name = "camera";
  cameraNode.camera = 0;
  // A glTF camera looks down its node's -Z with +Y up (glTF 2.0, 3.10.1): the node's transform is
  // world-from-view, the inverse of gluLookAt's view matrix.
  cameraNode.matrix = columns(glm::inverse(c.viewFromWorld()));
  roots.push_back(b.node(std::move(cameraNode)));

  for (std::size_t i = 0; i < s.lights.size(); ++i) addLight(model, b, roots, s.lights[i], int(i));

  model.buffers[0].uri = "scene.bin";
  tinygltf::Scene out;
  out.name = s.file.empty() ? "scene" : s.file.stem().string();
  out.nodes = roots;
  out.extras = valoExtras({{"lighting_model", scene::lightingModelName(s.lightingModel)},
                           {"ambient", vec(s.ambient)},
                           {"background", vec(s.background)},
                           {"variants",
                            {{"flat_normal", scene::nameOf(scene::kFlatNormalNames, s.variants.flatNormal)},
                             {"phong_normal", scene::nameOf(scene::kPhongNormalNames, s.variants.phongNormal)}}},
                           {"space", "render"},
                           {"origin", vec(origin)},
                           {"source", s.file.string()}});
  model.scenes.push_back(out);
  model.defaultScene = 0;
  return model;
}

}  // namespace

nlohmann::json cameraJson(const scene::Camera& c, const glm::dvec3& origin) {
  return {
      {"space", "render: the world translated by -origin, so the camera sits at the origin"},
      {"origin", vec(origin)},
      {"width", c.width},
      {"height", c.height},
      {"position", vec(c.position)},
      {"target", vec(c.target)},
      {"up", vec(c.up)},
      {"fov_y_deg", c.fovYDeg},
      {"aspect", c.aspect()},
      {"near", c.near},
      {"far", c.far},
      {"matrix_layout", "column-major: element [4 * column + row], as glUniformMatrix4dv with transpose false"},
      {"view", columns(c.viewFromWorld())},
      {"projection", columns(c.clipFromView())},
      {"clip_from_world", columns(c.clipFromWorld())},
      {"ndc_depth", "[-1, 1] as gluPerspective (OpenGL)"},
      {"pixel_centers", "pixel (i, j) is sampled at (i + 0.5, j + 0.5) pixels from the image's top-left corner"},
      {"row_order", "row 0 is the top of the image (a GL readback, bottom row first, is flipped)"},
      {"image", "linear RGB (no sRGB encoding), A = coverage, float EXR or 8-bit PNG"},
  };
}

ExportedFiles exportScene(const scene::Scene& world, const fs::path& dir, const ExportOptions& options) {
  const scene::Scene s = scene::sceneForFrame(world, options.width, options.height, options.lighting);
  const glm::dvec3 origin = world.camera.position;
  fs::create_directories(dir);
  const tinygltf::Model model = buildModel(s, options.segments, origin);
  const ExportedFiles files{dir / "scene.gltf", dir / "scene.bin", dir / "camera.json"};
  // tinygltf writes the .gltf and its .bin side by side; they are written into a private folder
  // and renamed into place, the .bin first, so a reader never sees a .gltf without its buffer.
  const fs::path staging = dir / fmt::format(".export.tmp-{}", ::getpid());
  fs::remove_all(staging);
  fs::create_directories(staging);
  tinygltf::TinyGLTF writer;
  const bool ok = writer.WriteGltfSceneToFile(&model, (staging / "scene.gltf").string(), false, false, true, false);
  if (!ok || !fs::exists(staging / "scene.bin")) {
    fs::remove_all(staging);
    throw scene::InputError(fmt::format("{}: cannot write the glTF files", dir.string()));
  }
  fs::rename(staging / "scene.bin", files.bin);
  fs::rename(staging / "scene.gltf", files.gltf);
  fs::remove_all(staging);
  scene::writeTextAtomically(files.camera, cameraJson(s.camera, origin).dump(2) + "\n");
  return files;
}

}  // namespace valo::exporter
