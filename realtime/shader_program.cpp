#include "realtime/shader_program.hpp"

#include <fmt/format.h>

#include "realtime/shader_log.hpp"
#include "realtime/shaders.hpp"
#include "scene/check.hpp"
#include "scene/frame_channels.hpp"

namespace valo::realtime {

ShaderSources shaderSources(const scene::Scene& frameScene, const RasterOptions& options, Shading shading,
                            const scene::LightingFeatures& features, int version) {
  VALO_DCHECK(shading != Shading::Scene, "a program draws one technique: the object's (objectShading)");
  std::size_t directional = 0, point = 0;
  for (const scene::Light& l : frameScene.lights)
    (std::holds_alternative<scene::DirectionalLight>(l) ? directional : point)++;
  static constexpr const char* shadingDefine[] = {"SHADING_FLAT", "SHADING_GOURAUD", "SHADING_PHONG", "SHADING_UNLIT",
                                                  "SHADING_WIREFRAME"};
  std::string header = fmt::format(
      "#version {} core\n#define {} 1\n#define INTERP {}\n#define SPECULAR {}\n#define AMBIENT {}\n"
      "#define NUM_DIRECTIONAL {}\n#define NUM_POINT {}\n#define AOV {}\n#define RENORMALIZE {}\n{}",
      version, shadingDefine[int(shading)],
      options.interpolation == Interpolation::Perspective ? "smooth" : "noperspective", int(features.specular),
      int(features.ambient), directional, point, int(options.aov),
      int(frameScene.variants.phongNormal == scene::PhongNormal::Renormalized),
      frameScene.lightingModel == scene::LightingModel::Phong ? "#define MODEL_PHONG 1\n" : "");
  if (version < 400) header += "#extension GL_ARB_separate_shader_objects : enable\n";
  ShaderSources s;
  s.user = !options.shaderLighting.empty();
  const std::string prefix = s.user ? fmt::format("{}#line {}\n{}#line 1\n{}\n#line {}\n", header, kInterfaceLine,
                                                  shaders::lighting_interface_glsl, options.shaderLighting, kStageLine)
                                    : header + shaders::lighting_interface_glsl + shaders::lighting_glsl;
  s.vertex = prefix + shaders::raster_vert;
  s.fragment = prefix + shaders::raster_frag;
  return s;
}

VertexStream vertexStream(const scene::Mesh& mesh, Shading shading, scene::FlatNormal flatNormal) {
  VertexStream s;
  if (shading != Shading::Flat && shading != Shading::Wireframe) {
    s.vertices.reserve(mesh.vertexCount() * 6);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
      s.vertices.insert(s.vertices.end(), {mesh.positions[v].x, mesh.positions[v].y, mesh.positions[v].z,
                                           mesh.normals[v].x, mesh.normals[v].y, mesh.normals[v].z});
    s.indices.reserve(mesh.triangles.size() * 3);
    for (const glm::uvec3& t : mesh.triangles) s.indices.insert(s.indices.end(), {t.x, t.y, t.z});
    return s;
  }
  s.attributes = 4;
  s.vertices.reserve(mesh.triangleCount() * 36);
  for (const glm::uvec3& t : mesh.triangles) {
    const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
    const bool provoking = flatNormal == scene::FlatNormal::Provoking;
    const glm::vec3 n = provoking ? mesh.normals[t.x] : glm::cross(b - a, c - a);
    const glm::vec3 centroid = provoking ? a : (a + b + c) / 3.0f;  // where the triangle is lit
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = mesh.positions[t[k]];
      const glm::vec3 normal = shading == Shading::Flat ? n : mesh.normals[t[k]];
      s.vertices.insert(s.vertices.end(), {p.x, p.y, p.z, normal.x, normal.y, normal.z, centroid.x, centroid.y,
                                           centroid.z, float(k == 0), float(k == 1), float(k == 2)});
    }
  }
  return s;
}

std::array<std::array<int, 4>, 1 + kAovTargets> targetChannels() {
  using C = scene::FrameChannel;
  return {{{offset(C::R), offset(C::G), offset(C::B), offset(C::A)},
           {offset(C::Z), offset(C::NX), offset(C::NY), offset(C::NZ)},
           {offset(C::Id), offset(C::AmbientR), offset(C::AmbientG), offset(C::AmbientB)},
           {offset(C::DiffuseR), offset(C::DiffuseG), offset(C::DiffuseB), -1},
           {offset(C::SpecularR), offset(C::SpecularG), offset(C::SpecularB), -1}}};
}

std::array<float, 4> targetClear(const scene::Scene& frameScene, int target) {
  if (target == 0)
    return {float(frameScene.background.x), float(frameScene.background.y), float(frameScene.background.z), 0.0f};
  return {target == 2 ? -1.0f : 0.0f, 0.0f, 0.0f, 0.0f};
}

}  // namespace valo::realtime
