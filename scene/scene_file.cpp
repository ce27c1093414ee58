#include "scene/scene_file.hpp"

#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "scene/error.hpp"
#include "scene/json_reader.hpp"
#include "scene/mesh_import.hpp"
#include "scene/unit_vector.hpp"

namespace valo::scene {
namespace {

class SceneReader {
 public:
  SceneReader(const DataPath& dataPath, std::filesystem::path sceneDir)
      : dataPath_(dataPath), sceneDir_(std::move(sceneDir)) {}

  Scene read(const JsonNode& root) {
    root.expectObject({"description", "camera", "lighting_model", "ambient", "background", "cull", "two_sided",
                       "lights", "objects", "variants"});
    Scene s;
    const Visibility sceneVisibility = visibility(root, Visibility{});
    if (auto d = root.find("description")) d->string();
    s.camera = camera(root.at("camera"));
    if (auto m = root.find("lighting_model")) s.lightingModel = m->choice(kLightingModelNames);
    if (auto a = root.find("ambient")) s.ambient = a->vec3AtLeast(0);
    if (auto b = root.find("background")) s.background = b->vec3AtLeast(0);
    if (auto v = root.find("variants")) s.variants = variants(*v);
    if (auto lights = root.find("lights"))
      for (std::size_t i = 0, n = lights->expectArray(); i < n; ++i) s.lights.push_back(light((*lights)[i]));
    const JsonNode objects = root.at("objects");
    std::set<std::string> names;
    for (std::size_t i = 0, n = objects.expectArray(); i < n; ++i) {
      s.objects.push_back(object(objects[i], sceneVisibility));
      s.objects.back().vertexNormals = s.variants.vertexNormals;
      if (!names.insert(s.objects.back().name).second)
        objects[i].at("name").fail(fmt::format("duplicate object name \"{}\"", s.objects.back().name));
    }
    return s;
  }

 private:
  static Camera camera(const JsonNode& n) {
    n.expectObject({"position", "target", "up", "fov_y_deg", "width", "height", "near", "far"});
    Camera c;
    c.position = n.at("position").vec3();
    c.target = n.at("target").vec3();
    if (auto up = n.find("up")) c.up = up->direction();
    c.fovYDeg = n.at("fov_y_deg").number();
    if (!(c.fovYDeg > 0 && c.fovYDeg < 180))
      n.at("fov_y_deg").fail(fmt::format("must be in (0, 180) (got {})", formatNumber(c.fovYDeg)));
    c.width = n.at("width").integer(1, 16384);
    c.height = n.at("height").integer(1, 16384);
    if (auto near = n.find("near")) c.near = near->numberAbove(0);
    if (auto far = n.find("far")) {
      c.far = far->number();
      if (!(c.far > c.near))
        far->fail(fmt::format("must be > near ({}) (got {})", formatNumber(c.near), formatNumber(c.far)));
    }
    if (!(c.far > c.near))
      n.fail(fmt::format("far ({}) must be > near ({})", formatNumber(c.far), formatNumber(c.near)));
    const glm::dvec3 view = c.target - c.position;
    if (!std::isfinite(view.x) || !std::isfinite(view.y) || !std::isfinite(view.z))
      n.at("target").fail("target - position overflows double: bring them nearer each other");
    if (view == glm::dvec3(0)) n.at("target").fail("must differ from camera.position");
    if (!(glm::length(glm::cross(unitVector(view), c.up)) > 1e-9))
      n.fail("up must not be parallel to the viewing direction (target - position)");
    return c;
  }

  static Light light(const JsonNode& n) {
    const std::string type = n.at("type").choice({"directional", "point"});
    if (type == "directional") {
      n.expectObject({"type", "direction", "intensity"});
      return DirectionalLight{n.at("direction").direction(), n.at("intensity").vec3AtLeast(0)};
    }
    n.expectObject({"type", "position", "intensity", "attenuation"});
    PointLight p{n.at("position").vec3(), n.at("intensity").vec3AtLeast(0)};
    if (auto a = n.find("attenuation")) {
      p.attenuation = a->vec3AtLeast(0);
      if (!(p.attenuation.x + p.attenuation.y + p.attenuation.z > 0)) a->fail("must not be all zero");
    }
    return p;
  }

  // `cull` and `two_sided` of a scene or an object, over the defaults given.
  static Visibility visibility(const JsonNode& n, Visibility v) {
    if (auto c = n.find("cull")) v.cull = c->choice(kCullModeNames);
    if (auto t = n.find("two_sided")) v.twoSided = t->boolean();
    return v;
  }

  Object object(const JsonNode& n, const Visibility& sceneVisibility) {
    n.expectObject({"name", "shape", "transform", "material", "tessellation", "cull", "two_sided", "shading"});
    Object o;
    o.name = n.at("name").string();
    if (o.name.empty()) n.at("name").fail("must not be empty");
    o.shape = shape(n.at("shape"));
    if (auto t = n.find("transform")) o.transform = transform(*t);
    o.material = material(n.at("material"));
    o.tessellation = defaultTessellation(o.shape);
    if (auto t = n.find("tessellation")) o.tessellation = tessellation(*t, o.shape);
    o.visibility = visibility(n, sceneVisibility);
    if (auto v = n.find("shading")) o.shading = v->choice(kObjectShadingNames);
    return o;
  }

  static Variants variants(const JsonNode& n) {
    n.expectObject({"flat_normal", "vertex_normals", "phong_normal"});
    Variants v;
    if (auto f = n.find("flat_normal")) v.flatNormal = f->choice(kFlatNormalNames);
    if (auto f = n.find("vertex_normals")) v.vertexNormals = f->choice(kVertexNormalsNames);
    if (auto f = n.find("phong_normal")) v.phongNormal = f->choice(kPhongNormalNames);
    return v;
  }

  // Per-channel coefficients (valo's form), or with `colour` the thesis' I·c: scalar
  // coefficients, each times the object's colour (the highlight then takes the colour too).
  static Material material(const JsonNode& n) {
    n.expectObject({"kd", "ks", "ka", "shininess", "colour"});
    Material m;
    const auto colour = n.find("colour");
    const glm::dvec3 c = colour ? colour->vec3AtLeast(0) : glm::dvec3(1);
    const auto coefficient = [&](const JsonNode& k) {
      if (!colour) return k.vec3AtLeast(0);
      if (!k.json().is_number()) k.fail("must be a number with \"colour\" (the thesis' I·c form)");
      return k.numberAtLeast(0) * c;
    };
    m.kd = coefficient(n.at("kd"));
    m.ka = m.kd;  // the thesis' form k_d I_a
    m.ks = glm::dvec3(0);
    if (auto ks = n.find("ks")) m.ks = coefficient(*ks);
    if (auto ka = n.find("ka")) m.ka = coefficient(*ka);
    if (auto s = n.find("shininess")) m.shininess = s->numberAbove(0);
    return m;
  }

  static Transform transform(const JsonNode& n) {
    n.expectObject({"translate", "rotate_deg", "scale"});
    Transform t;
    if (auto v = n.find("translate")) t.translate = v->vec3();
    if (auto v = n.find("rotate_deg")) t.rotateDeg = v->vec3();
    if (auto v = n.find("scale")) {
      if (v->json().is_number())
        t.scale = glm::dvec3(v->numberAbove(0));
      else {
        t.scale = v->vec3();
        for (std::size_t i = 0; i < 3; ++i) (*v)[i].numberAbove(0);
      }
    }
    return t;
  }

  Shape shape(const JsonNode& n) {
    const std::string type = n.at("type").choice({"sphere", "plane", "torus", "mesh"});
    if (type == "sphere") {
      n.expectObject({"type", "center", "radius"});
      Sphere s;
      if (auto c = n.find("center")) s.center = c->vec3();
      s.radius = n.at("radius").numberAbove(0);
      return s;
    }
    if (type == "plane") {
      n.expectObject({"type", "center", "normal", "size"});
      Plane p;
      if (auto c = n.find("center")) p.center = c->vec3();
      if (auto nn = n.find("normal")) p.normal = nn->direction();
      const JsonNode size = n.at("size");
      if (size.json().is_number()) {
        p.size = glm::dvec2(size.numberAbove(0));
      } else {
        if (size.expectArray() != 2)
          size.fail(fmt::format("must be a number or [width, depth] (got {} elements)", size.json().size()));
        p.size = {size[0].numberAbove(0), size[1].numberAbove(0)};
      }
      return p;
    }
    if (type == "torus") {
      n.expectObject({"type", "center", "axis", "major_radius", "minor_radius"});
      Torus t;
      if (auto c = n.find("center")) t.center = c->vec3();
      if (auto a = n.find("axis")) t.axis = a->direction();
      t.majorRadius = n.at("major_radius").numberAbove(0);
      t.minorRadius = n.at("minor_radius").numberAbove(0);
      if (!(t.minorRadius < t.majorRadius))
        n.at("minor_radius")
            .fail(fmt::format("must be < major_radius ({}) for a ring torus (got {})", formatNumber(t.majorRadius),
                              formatNumber(t.minorRadius)));
      return t;
    }
    n.expectObject({"type", "path", "normals", "crease_angle_deg"});
    MeshShape m;
    m.path = n.at("path").string();
    if (auto s = n.find("normals")) {
      const std::string source = s->choice({"auto", "file", "generate"});
      m.options.normals = source == "auto"   ? NormalSource::Auto
                          : source == "file" ? NormalSource::File
                                             : NormalSource::Generate;
    }
    if (auto c = n.find("crease_angle_deg")) {
      m.options.creaseAngleDeg = c->numberAtLeast(0);
      if (m.options.creaseAngleDeg > 180)
        c->fail(fmt::format("must be in [0, 180] (got {})", formatNumber(m.options.creaseAngleDeg)));
    }
    const auto resolved = dataPath_.resolve(m.path, sceneDir_);
    if (!resolved) {
      std::string searched = sceneDir_.empty() ? "." : sceneDir_.string();
      for (const auto& d : dataPath_.dirs()) searched += ", " + d.string();
      n.at("path").fail(fmt::format("mesh file \"{}\" not found (searched: {})", m.path.string(), searched));
    }
    m.resolvedPath = *resolved;
    auto& cached = meshes_[{m.resolvedPath.string(), m.options.normals, m.options.creaseAngleDeg}];
    if (!cached) cached = std::make_shared<const Mesh>(importMesh(m.resolvedPath, m.options).mesh);
    m.mesh = cached;
    return m;
  }

  static Tessellation tessellation(const JsonNode& n, const Shape& shape) {
    switch (shape.index()) {
      case 0: {  // sphere
        n.expectObject({"segments", "rings", "subdivisions"});
        if (n.has("subdivisions")) {
          if (n.has("segments") || n.has("rings"))
            n.fail("use either segments/rings (UV sphere) or subdivisions (icosphere), not both");
          return IcosphereTessellation{n.at("subdivisions").integer(0, 12)};
        }
        UvSphereTessellation t;
        if (auto s = n.find("segments")) t.segments = s->integer(3, 1 << 16), t.rings = std::max(2, t.segments / 2);
        if (auto r = n.find("rings")) t.rings = r->integer(2, 1 << 16);
        return t;
      }
      case 1: {  // plane
        n.expectObject({"segments"});
        PlaneTessellation t;
        if (auto s = n.find("segments")) t.segments = s->integer(1, 1 << 16);
        return t;
      }
      case 2: {  // torus
        n.expectObject({"major", "minor"});
        TorusTessellation t;
        if (auto s = n.find("major")) t.major = s->integer(3, 1 << 16);
        if (auto s = n.find("minor")) t.minor = s->integer(3, 1 << 16);
        return t;
      }
      default:
        n.fail("a mesh is drawn as imported and takes no tessellation");
    }
  }

  const DataPath& dataPath_;
  std::filesystem::path sceneDir_;
  std::map<std::tuple<std::string, NormalSource, double>, std::shared_ptr<const Mesh>> meshes_;
};

}  // namespace

namespace {

Scene readScene(const JsonDocument& doc, const DataPath& dataPath) {
  Scene scene = SceneReader(dataPath, doc.file().parent_path()).read(doc.root());
  scene.file = doc.file();
  return scene;
}

}  // namespace

Scene parseScene(std::string text, const std::filesystem::path& file, const DataPath& dataPath) {
  return readScene(*JsonDocument::parse(std::move(text), file), dataPath);
}

Scene loadScene(const std::filesystem::path& file, const DataPath& dataPath) {
  return readScene(*JsonDocument::load(file), dataPath);
}

}  // namespace valo::scene
