// minimal-renderer: what an engine does to be gated by valo, in one file. It loads the scene that
// `valo export` wrote (scene.gltf through tinygltf, camera.json through nlohmann-json), draws every
// mesh with Phong shading (per-pixel lighting with the interpolated, renormalized normal) at the
// pixel centres valo samples, and writes a linear float EXR with A as coverage
// (docs/external-renderers.md, "What an engine must follow").
//
//   minimal-renderer SCENE.gltf CAMERA.json OUT.exr [phong|blinn-phong] [--bug=NAME]
//                    [--noise=SIGMA --seed=N]
//
// --noise=SIGMA adds zero-mean Gaussian noise of standard deviation SIGMA to every value, drawn
// from a generator seeded with --seed: one frame of a stochastic renderer (a path tracer's, a
// TAA frame's), which valo's bias(α) gate judges over frames of different seeds.
// --bug=unnormalized-normal skips the renormalization of the interpolated normal, and
// --bug=unnormalized-half builds Blinn's half vector from unnormalized L and V: the realistic
// mistakes valo's `same` gate must catch (examples/suite.json).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

namespace {

using glm::dvec3;
using glm::dvec4;

struct Material {
  dvec3 ka{0}, kd{0.8}, ks{0};
  double shininess = 1;
  std::string cull = "back";
  bool twoSided = false;
};

struct Light {
  bool directional = true;
  dvec3 vector{0};  // direction of travel, or position
  dvec3 intensity{1};
  dvec3 attenuation{1, 0, 0};
};

struct Vertex {
  dvec3 position, normal;
};

dvec3 vec3(const tinygltf::Value& v) {
  return {v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble(), v.Get(2).GetNumberAsDouble()};
}

// Tightly packed accessor data (what valo export writes).
template <class T>
const T* data(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[accessor];
  const tinygltf::BufferView& v = m.bufferViews[a.bufferView];
  return reinterpret_cast<const T*>(m.buffers[v.buffer].data.data() + v.byteOffset + a.byteOffset);
}

dvec3 column(const std::vector<double>& m, int c) { return {m[4 * c], m[4 * c + 1], m[4 * c + 2]}; }

struct Options {
  bool blinn = false, unnormalizedNormal = false, unnormalizedHalf = false;
  double noise = 0;
  unsigned long long seed = 0;
};

dvec3 shade(const Options& o, const Material& m, const std::vector<Light>& lights, const dvec3& ambient, const dvec3& p,
            dvec3 n) {
  if (!o.unnormalizedNormal) n = glm::normalize(n);
  const dvec3 toEye = -p;  // the camera sits at the render-space origin
  const dvec3 v = glm::normalize(toEye);
  dvec3 colour = m.ka * ambient;
  for (const Light& light : lights) {
    dvec3 toLight = light.directional ? -light.vector : light.vector - p;
    double factor = 1;
    if (!light.directional) {
      const double d = glm::length(toLight);
      factor = 1 / (light.attenuation.x + light.attenuation.y * d + light.attenuation.z * d * d);
    }
    const dvec3 l = glm::normalize(toLight);
    const double nl = glm::dot(n, l);
    if (nl <= 0) continue;
    double spec = 0;
    if (o.blinn) {
      const dvec3 sum = o.unnormalizedHalf ? toLight + toEye : l + v;
      if (glm::length(sum) > 0) spec = std::max(0.0, glm::dot(n, glm::normalize(sum)));
    } else {
      spec = std::max(0.0, glm::dot(v, 2 * nl * n - l));
    }
    colour += factor * light.intensity * (m.kd * nl + m.ks * std::pow(spec, m.shininess));
  }
  return colour;
}

int fail(const std::string& what) {
  std::fprintf(stderr, "minimal-renderer: %s\n", what.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args;
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bug=unnormalized-normal")
      o.unnormalizedNormal = true;
    else if (a == "--bug=unnormalized-half")
      o.unnormalizedHalf = true;
    else if (a.rfind("--noise=", 0) == 0)
      o.noise = std::strtod(a.c_str() + 8, nullptr);
    else if (a.rfind("--seed=", 0) == 0)
      o.seed = std::strtoull(a.c_str() + 7, nullptr, 10);
    else
      args.push_back(a);
  }
  if (args.size() < 3 || args.size() > 4)
    return fail(
        "usage: minimal-renderer SCENE.gltf CAMERA.json OUT.exr [phong|blinn-phong] [--bug=NAME] "
        "[--noise=SIGMA --seed=N]");
  if (!(o.noise >= 0)) return fail("--noise must be a standard deviation of 0 or more");

  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadASCIIFromFile(&model, &err, &warn, args[0])) return fail(args[0] + ": " + err);
  std::ifstream cameraFile(args[1]);
  const nlohmann::json camera = nlohmann::json::parse(cameraFile, nullptr, false);
  if (camera.is_discarded()) return fail(args[1] + ": not JSON");
  const int width = camera["width"], height = camera["height"];
  const std::vector<double> clip = camera["clip_from_world"];
  glm::dmat4 clipFromWorld;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) clipFromWorld[c][r] = clip[4 * c + r];

  const tinygltf::Value& sceneExtras = model.scenes[0].extras.Get("valo");
  const dvec3 ambient = vec3(sceneExtras.Get("ambient")), background = vec3(sceneExtras.Get("background"));
  o.blinn = (args.size() == 4 ? args[3] : sceneExtras.Get("lighting_model").Get<std::string>()) == "blinn-phong";

  // Lights: KHR_lights_punctual on nodes (colour x intensity; -Z of a directional light's node);
  // attenuation, which glTF has no word for, from extras.valo.
  std::vector<Light> lights;
  for (const tinygltf::Node& node : model.nodes) {
    const auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext == node.extensions.end()) continue;
    const tinygltf::Light& l = model.lights[ext->second.Get("light").GetNumberAsInt()];
    Light light;
    light.directional = l.type == "directional";
    light.intensity = dvec3(l.color[0], l.color[1], l.color[2]) * l.intensity;
    light.vector = light.directional ? -column(node.matrix, 2)
                                     : dvec3(node.translation[0], node.translation[1], node.translation[2]);
    if (l.extras.Has("valo") && l.extras.Get("valo").Has("attenuation"))
      light.attenuation = vec3(l.extras.Get("valo").Get("attenuation"));
    lights.push_back(light);
  }

  std::vector<float> image(std::size_t(width) * height * 4);
  for (std::size_t p = 0; p < std::size_t(width) * height; ++p)
    for (int c = 0; c < 3; ++c) image[4 * p + c] = float(background[c]);
  std::vector<double> nearest(std::size_t(width) * height, 0);  // 1/w of the nearest surface so far

  for (const tinygltf::Mesh& mesh : model.meshes)
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      const tinygltf::Value& mx = model.materials[prim.material].extras.Get("valo");
      Material m;
      m.ka = vec3(mx.Get("ka")), m.kd = vec3(mx.Get("kd")), m.ks = vec3(mx.Get("ks"));
      m.shininess = mx.Get("shininess").GetNumberAsDouble();
      m.cull = mx.Get("cull").Get<std::string>();
      m.twoSided = mx.Get("two_sided").Get<bool>();
      const auto* pos = data<float>(model, prim.attributes.at("POSITION"));
      const auto* nor = data<float>(model, prim.attributes.at("NORMAL"));
      const auto* idx = data<std::uint32_t>(model, prim.indices);
      const std::size_t triangles = model.accessors[prim.indices].count / 3;
      for (std::size_t t = 0; t < triangles; ++t) {
        Vertex v[3];
        dvec4 c[3];
        double sx[3], sy[3];
        bool behind = false;
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t i = idx[3 * t + k];
          v[k] = {dvec3(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]), dvec3(nor[3 * i], nor[3 * i + 1], nor[3 * i + 2])};
          c[k] = clipFromWorld * dvec4(v[k].position, 1);
          behind |= c[k].w <= 0;  // no near-plane clipping in this example: such triangles are skipped
          sx[k] = (c[k].x / c[k].w + 1) * 0.5 * width;
          sy[k] = (1 - c[k].y / c[k].w) * 0.5 * height;  // row 0 at the top
        }
        if (behind) continue;
        // Twice the signed area in window coordinates (y down): negative is counter-clockwise as seen.
        const double area = (sx[1] - sx[0]) * (sy[2] - sy[0]) - (sx[2] - sx[0]) * (sy[1] - sy[0]);
        if (area == 0) continue;
        const bool front = area < 0;
        if ((m.cull == "back" && !front) || (m.cull == "front" && front)) continue;
        const int x0 = std::max(0, int(std::floor(std::min({sx[0], sx[1], sx[2]})))),
                  x1 = std::min(width - 1, int(std::ceil(std::max({sx[0], sx[1], sx[2]})))),
                  y0 = std::max(0, int(std::floor(std::min({sy[0], sy[1], sy[2]})))),
                  y1 = std::min(height - 1, int(std::ceil(std::max({sy[0], sy[1], sy[2]}))));
        for (int y = y0; y <= y1; ++y)
          for (int x = x0; x <= x1; ++x) {
            const double px = x + 0.5, py = y + 0.5;  // the pixel centre
            double b[3];
            for (int k = 0; k < 3; ++k) {
              const int a = (k + 1) % 3, d = (k + 2) % 3;
              b[k] = ((sx[d] - sx[a]) * (py - sy[a]) - (sy[d] - sy[a]) * (px - sx[a])) / area;
            }
            if (b[0] < 0 || b[1] < 0 || b[2] < 0) continue;
            // Perspective-correct weights: screen-space barycentrics over w, renormalized.
            double q[3], invW = 0;
            for (int k = 0; k < 3; ++k) invW += q[k] = b[k] / c[k].w;
            const std::size_t pixel = std::size_t(y) * width + x;
            if (invW <= nearest[pixel]) continue;
            nearest[pixel] = invW;
            dvec3 p(0), n(0);
            for (int k = 0; k < 3; ++k) {
              p += q[k] / invW * v[k].position;
              n += q[k] / invW * v[k].normal;
            }
            if (!front && m.twoSided) n = -n;
            const dvec3 colour = shade(o, m, lights, ambient, p, n);
            for (int k = 0; k < 3; ++k) image[4 * pixel + k] = float(colour[k]);
            image[4 * pixel + 3] = 1;
          }
      }
    }

  if (o.noise > 0) {
    std::mt19937_64 random(o.seed);
    std::normal_distribution<double> noise(0, o.noise);
    for (std::size_t p = 0; p < std::size_t(width) * height; ++p)
      for (int c = 0; c < 3; ++c) image[4 * p + c] += float(noise(random));
  }

  const auto out = OIIO::ImageOutput::create(args[2]);
  const OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::FLOAT);
  if (!out || !out->open(args[2], spec) || !out->write_image(OIIO::TypeDesc::FLOAT, image.data()) || !out->close())
    return fail(args[2] + ": cannot write the image");
  return 0;
}
