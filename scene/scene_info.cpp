#include "scene/scene_info.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace valo::scene {
namespace {

nlohmann::json vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

std::string text(const nlohmann::json& v) {
  return fmt::format("({:g}, {:g}, {:g})", v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
}

nlohmann::json shapeJson(const Shape& shape) {
  struct {
    nlohmann::json operator()(const Sphere& s) const {
      return {{"type", "sphere"}, {"center", vec(s.center)}, {"radius", s.radius}};
    }
    nlohmann::json operator()(const Plane& p) const {
      return {{"type", "plane"}, {"center", vec(p.center)}, {"normal", vec(p.normal)}, {"size", {p.size.x, p.size.y}}};
    }
    nlohmann::json operator()(const Torus& t) const {
      return {{"type", "torus"},
              {"center", vec(t.center)},
              {"axis", vec(t.axis)},
              {"major_radius", t.majorRadius},
              {"minor_radius", t.minorRadius}};
    }
    nlohmann::json operator()(const MeshShape& m) const {
      return {{"type", "mesh"}, {"path", m.path.string()}, {"resolved_path", m.resolvedPath.string()}};
    }
  } visitor;
  return std::visit(visitor, shape);
}

}  // namespace

nlohmann::json sceneInfo(const Scene& scene, int segments) {
  const Camera& c = scene.camera;
  nlohmann::json info = {{"scene", scene.file.string()},
                         {"camera",
                          {{"position", vec(c.position)},
                           {"target", vec(c.target)},
                           {"up", vec(c.up)},
                           {"fov_y_deg", c.fovYDeg},
                           {"width", c.width},
                           {"height", c.height},
                           {"near", c.near},
                           {"far", c.far}}},
                         {"lighting_model", lightingModelName(scene.lightingModel)},
                         {"ambient", vec(scene.ambient)},
                         {"background", vec(scene.background)},
                         {"lights", nlohmann::json::array()},
                         {"objects", nlohmann::json::array()}};
  for (const Light& light : scene.lights)
    info["lights"].push_back(std::visit(
        [](const auto& l) -> nlohmann::json {
          if constexpr (std::is_same_v<std::decay_t<decltype(l)>, PointLight>)
            return {{"type", "point"},
                    {"position", vec(l.position)},
                    {"intensity", vec(l.intensity)},
                    {"attenuation", vec(l.attenuation)}};
          else
            return {{"type", "directional"}, {"direction", vec(l.direction)}, {"intensity", vec(l.intensity)}};
        },
        light));
  Bounds all;
  std::size_t triangles = 0, vertices = 0;
  for (const Object& o : scene.objects) {
    const Mesh mesh = objectMesh(o, segments);
    const Bounds b = mesh.bounds();
    all.extend(b);
    triangles += mesh.triangleCount();
    vertices += mesh.vertexCount();
    info["objects"].push_back({{"name", o.name},
                               {"shape", shapeJson(o.shape)},
                               {"tessellation", describe(effectiveTessellation(o, segments))},
                               {"triangles", mesh.triangleCount()},
                               {"vertices", mesh.vertexCount()},
                               {"closed", mesh.closed},
                               {"bounds", {{"min", vec(b.min)}, {"max", vec(b.max)}}}});
  }
  info["triangles"] = triangles;
  info["vertices"] = vertices;
  if (!all.empty()) info["bounds"] = {{"min", vec(all.min)}, {"max", vec(all.max)}};
  return info;
}

std::string sceneInfoText(const nlohmann::json& info) {
  const auto& c = info["camera"];
  std::string s = fmt::format("scene: {}\n", info["scene"].get<std::string>());
  s += fmt::format("camera: {}x{}, fov_y {:g} deg, {} -> {}, near {:g}, far {:g}\n", c["width"].get<int>(),
                   c["height"].get<int>(), c["fov_y_deg"].get<double>(), text(c["position"]), text(c["target"]),
                   c["near"].get<double>(), c["far"].get<double>());
  s += fmt::format("lighting: {}, ambient {}\n", info["lighting_model"].get<std::string>(), text(info["ambient"]));
  s += fmt::format("lights: {}\n", info["lights"].size());
  for (const auto& l : info["lights"]) {
    if (l["type"] == "point")
      s += fmt::format("  point        at {}  intensity {}  attenuation {}\n", text(l["position"]),
                       text(l["intensity"]), text(l["attenuation"]));
    else
      s += fmt::format("  directional  towards {}  intensity {}\n", text(l["direction"]), text(l["intensity"]));
  }
  s += fmt::format("objects: {}\n", info["objects"].size());
  for (const auto& o : info["objects"])
    s += fmt::format("  {:<12} {:<7} {:<20} {:>9} triangles {:>9} vertices  {}\n", o["name"].get<std::string>(),
                     o["shape"]["type"].get<std::string>(), o["tessellation"].get<std::string>(),
                     o["triangles"].get<std::size_t>(), o["vertices"].get<std::size_t>(),
                     o["closed"].get<bool>() ? "closed" : "open");
  s += fmt::format("total: {} triangles, {} vertices\n", info["triangles"].get<std::size_t>(),
                   info["vertices"].get<std::size_t>());
  if (info.contains("bounds"))
    s += fmt::format("bounds: {} .. {}\n", text(info["bounds"]["min"]), text(info["bounds"]["max"]));
  return s;
}

}  // namespace valo::scene
