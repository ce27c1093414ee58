#pragma once
// An independent oracle for the reference's visibility: every primitive of a scene intersected
// with each pixel's ray in long double, no Embree, no bounds, no packets, no shared intersection
// code. It re-derives the primary ray from the camera's definition (docs/conventions.md), the
// closed forms (a textbook quadratic for the sphere, the plane's rectangle, the torus by dense
// sampling of its implicit function and bisection, triangles by their plane and edge areas) and
// the lighting equations (scene/lighting.hpp's definitions, written out again).
//
// Every candidate hit carries whether the arithmetic could decide it: a triangle hit within
// kEdge (barycentric) of an edge, a sphere grazed, a rectangle's border, a torus' near-tangent
// sample, or a depth within kDepthTie of the near or far plane is ambiguous, since float or
// double rounding may take it either way. A pixel's visible object is certain only when every
// way of deciding the ambiguous candidates gives the same object; its depth and shading are
// certain only when the nearest candidate is certain and no other lies within kDepthTie of it.

#include <algorithm>
#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.hpp"
#include "scene/visibility.hpp"

namespace valo::reference::oracle {

using LD = long double;
using V = glm::vec<3, LD, glm::defaultp>;
using M4 = glm::mat<4, 4, LD, glm::defaultp>;

constexpr LD kEdge = 1e-6L;      // barycentric margin: Embree's float hit may fall either side
constexpr LD kDepthTie = 1e-9L;  // relative depth: two surfaces this close may be ordered either way

// The primary ray through image point (x, y): through the pixel centre on the image plane at
// distance 1 with half-height tan(fov_y / 2), row 0 at the top; unit length.
inline V rayDirection(const scene::Camera& c, LD x, LD y) {
  const V eye(c.position), target(c.target), up(c.up);
  const V forward = glm::normalize(target - eye);
  const V right = glm::normalize(glm::cross(forward, up));
  const V trueUp = glm::cross(right, forward);
  const LD t = std::tan(LD(c.fovYDeg) * 3.14159265358979323846264338327950288L / 360);
  const LD u = (2 * x / c.width - 1) * t * c.width / c.height, v = (1 - 2 * y / c.height) * t;
  return glm::normalize(forward + u * right + v * trueUp);
}

// Phong's and Blinn's lighting equations, written out in long double.
inline V lighting(const scene::Scene& s, const scene::Material& m, const V& P, const V& N, const V& eye) {
  const V Vw = glm::normalize(eye - P);
  V I = V(m.ka) * V(s.ambient);
  for (const scene::Light& light : s.lights) {
    V L, intensity;
    if (const auto* d = std::get_if<scene::DirectionalLight>(&light)) {
      L = -glm::normalize(V(d->direction));
      intensity = V(d->intensity);
    } else {
      const auto& p = std::get<scene::PointLight>(light);
      const V toLight = V(p.position) - P;
      const LD dist = glm::length(toLight);
      L = toLight / dist;
      intensity =
          V(p.intensity) / (LD(p.attenuation.x) + LD(p.attenuation.y) * dist + LD(p.attenuation.z) * dist * dist);
    }
    const LD NL = glm::dot(N, L);
    if (NL <= 0) continue;
    LD base;
    if (s.lightingModel == scene::LightingModel::Phong)
      base = glm::dot(Vw, 2 * NL * N - L);
    else
      base = glm::dot(N, glm::normalize(L + Vw));
    const LD spec = base > 0 ? std::pow(base, LD(m.shininess)) : 0;
    I += intensity * (V(m.kd) * NL + V(m.ks) * spec);
  }
  return I;
}

// One surface the ray crosses.
struct Candidate {
  int object = -1;
  LD depth = 0;       // view depth: distance along the viewing direction
  bool front = true;  // the ray meets the surface's front (its normal points towards the eye)
  bool certain = true;
  V position{0}, normal{0};  // world; the shading normal, unit, as the surface defines it
};

// What the oracle sees at one pixel.
struct Pixel {
  int object = -1;  // -1: background
  bool objectCertain = true;
  bool valueCertain = true;  // depth, normal and colour below are decided
  LD depth = 0;
  V normal{0}, colour{0};
  bool front = true;
};

class BruteForceCaster {
 public:
  // `s` in render space as the reference builds it (scene::sceneForFrame), so that the meshes are
  // the very float triangles the reference casts against.
  explicit BruteForceCaster(const scene::Scene& s) : scene_(s) {
    const scene::Camera& c = s.camera;
    eye_ = V(c.position);
    forward_ = glm::normalize(V(c.target) - eye_);
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const scene::Object& o = s.objects[i];
      Placed p;
      p.worldFromObject = M4(o.transform.worldFromObject());
      p.objectFromWorld = glm::inverse(p.worldFromObject);
      if (std::holds_alternative<scene::MeshShape>(o.shape)) {
        p.mesh = scene::objectMesh(o);
        // A sphere around the vertices, only to skip the triangles of a mesh the ray cannot meet.
        V centre(0);
        for (const glm::vec3& v : p.mesh.positions) centre += V(v);
        centre /= LD(p.mesh.positions.size());
        LD radius = 0;
        for (const glm::vec3& v : p.mesh.positions) radius = std::max(radius, glm::length(V(v) - centre));
        p.centre = centre, p.radius = radius * (1 + 1e-6L) + 1e-9L;
      }
      placed_.push_back(std::move(p));
    }
  }

  Pixel cast(LD x, LD y) const {
    const V d = rayDirection(scene_.camera, x, y);
    std::vector<Candidate> all;
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) candidates(int(i), d, all);
    std::erase_if(all, [&](const Candidate& c) { return !visible(c); });
    std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.depth < b.depth; });
    Pixel px;
    // The visible object is the first certain candidate's, unless an ambiguous one in front of it
    // (or tied with it) belongs to another object.
    const auto firstCertain = std::find_if(all.begin(), all.end(), [](const Candidate& c) { return c.certain; });
    const int seen = firstCertain == all.end() ? -1 : firstCertain->object;
    const LD limit = firstCertain == all.end() ? INFINITY : firstCertain->depth * (1 + kDepthTie);
    for (const Candidate& c : all)
      if (c.depth <= limit && c.object != seen && (&c != &*firstCertain)) px.objectCertain = false;
    px.object = seen;
    if (all.empty()) return px;
    const Candidate& c = all.front();
    px.valueCertain = px.objectCertain && c.certain && (all.size() < 2 || all[1].depth > c.depth * (1 + kDepthTie));
    px.depth = c.depth;
    px.front = c.front;
    px.normal = c.normal;
    if (!c.front && twoSided(c.object)) px.normal = -px.normal;
    px.colour = lighting(scene_, scene_.objects[std::size_t(c.object)].material, c.position, px.normal, eye_);
    return px;
  }

 private:
  struct Placed {
    M4 worldFromObject{1}, objectFromWorld{1};
    scene::Mesh mesh;  // meshes only: world space, as objectMesh draws them
    V centre{0};
    LD radius = 0;  // and a sphere that holds them
  };

  scene::CullMode cull(int object) const { return scene_.objects[std::size_t(object)].visibility.cull; }
  bool twoSided(int object) const { return scene_.objects[std::size_t(object)].visibility.twoSided; }
  bool visible(const Candidate& c) const {
    switch (cull(c.object)) {
      case scene::CullMode::Back:
        return c.front;
      case scene::CullMode::Front:
        return !c.front;
      case scene::CullMode::None:
        return true;
    }
    return true;
  }

  // Adds the candidate at world parameter t of the unit ray (eye, d), if within [near, far].
  void add(std::vector<Candidate>& out, int object, const V& d, LD t, bool front, bool certain, const V& normal) const {
    const LD depth = t * glm::dot(d, forward_);
    const scene::Camera& c = scene_.camera;
    if (!(depth > LD(c.near) * (1 - kDepthTie) && depth < LD(c.far) * (1 + kDepthTie))) return;
    const bool atPlane =
        std::abs(depth - LD(c.near)) <= kDepthTie * LD(c.near) || std::abs(depth - LD(c.far)) <= kDepthTie * LD(c.far);
    out.push_back({object, depth, front, certain && !atPlane, eye_ + t * d, glm::normalize(normal)});
  }

  void candidates(int object, const V& d, std::vector<Candidate>& out) const {
    const Placed& p = placed_[std::size_t(object)];
    const scene::Shape& shape = scene_.objects[std::size_t(object)].shape;
    if (std::holds_alternative<scene::MeshShape>(shape)) {
      const V f = eye_ - p.centre;
      const LD b = glm::dot(f, d);
      if (glm::dot(f, f) - b * b > p.radius * p.radius) return;
      return triangles(object, p.mesh, d, out);
    }
    // The ray in object space; an affine map keeps the ray parameter.
    const V o = V(p.objectFromWorld * glm::vec<4, LD, glm::defaultp>(eye_, 1));
    const V e = V(p.objectFromWorld * glm::vec<4, LD, glm::defaultp>(d, 0));
    const auto toWorldNormal = [&](const V& n) {
      return V(glm::transpose(p.objectFromWorld) * glm::vec<4, LD, glm::defaultp>(n, 0));
    };
    if (const auto* s = std::get_if<scene::Sphere>(&shape)) {
      const V f = o - V(s->center);
      const LD a = glm::dot(e, e), b = glm::dot(f, e), c = glm::dot(f, f) - LD(s->radius) * LD(s->radius);
      const LD disc = b * b - a * c;
      if (disc < 0) return;
      const bool grazing = disc < 1e-9L * a * LD(s->radius) * LD(s->radius);
      for (const LD t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
        const V n = o + t * e - V(s->center);
        add(out, object, d, t, glm::dot(e, n) < 0, !grazing, toWorldNormal(n));
      }
    } else if (const auto* pl = std::get_if<scene::Plane>(&shape)) {
      const V n(pl->normal);
      const LD denom = glm::dot(e, n);
      if (denom == 0) return;
      const LD t = glm::dot(V(pl->center) - o, n) / denom;
      const scene::AxisFrame f = scene::axisFrame(pl->normal);
      const V q = o + t * e - V(pl->center);
      const LD u = std::abs(glm::dot(q, V(f.u))) / (LD(pl->size.x) / 2),
               w = std::abs(glm::dot(q, V(f.w))) / (LD(pl->size.y) / 2);
      if (u > 1 + 1e-9L || w > 1 + 1e-9L) return;
      add(out, object, d, t, denom < 0, u < 1 - 1e-9L && w < 1 - 1e-9L, toWorldNormal(n));
    } else if (const auto* tor = std::get_if<scene::Torus>(&shape)) {
      torus(object, *tor, o, e, d, toWorldNormal, out);
    }
  }

  void triangles(int object, const scene::Mesh& m, const V& d, std::vector<Candidate>& out) const {
    for (const glm::uvec3& tri : m.triangles) {
      const V A(m.positions[tri.x]), B(m.positions[tri.y]), C(m.positions[tri.z]);
      const V n = glm::cross(B - A, C - A);
      const LD denom = glm::dot(d, n), n2 = glm::dot(n, n);
      if (denom == 0 || n2 == 0) continue;
      const LD t = glm::dot(A - eye_, n) / denom;
      if (!(t > 0)) continue;
      const V P = eye_ + t * d;
      // Barycentrics from the signed areas of the sub-triangles.
      const LD b0 = glm::dot(glm::cross(C - B, P - B), n) / n2, b1 = glm::dot(glm::cross(A - C, P - C), n) / n2;
      const LD b2 = 1 - b0 - b1;
      const LD least = std::min({b0, b1, b2});
      if (least < -kEdge) continue;
      const V N = b0 * V(m.normals[tri.x]) + b1 * V(m.normals[tri.y]) + b2 * V(m.normals[tri.z]);
      // Grazing a triangle's plane, the depth itself is ill-conditioned.
      const bool grazing = denom * denom < 1e-12L * n2;
      add(out, object, d, t, denom<0, least> kEdge && !grazing, N);
    }
  }

  // The torus' implicit function (rho - R)^2 + y^2 - r^2 in its axis frame, sampled densely along
  // the ray inside the bounding sphere; each sign change bisected. A local minimum of |g| that
  // comes close to 0 without a sign change is a near-tangent crossing the samples may miss.
  template <typename ToWorld>
  void torus(int object, const scene::Torus& tor, const V& o, const V& e, const V& d, const ToWorld& toWorldNormal,
             std::vector<Candidate>& out) const {
    const scene::AxisFrame f = scene::axisFrame(tor.axis);
    const V u(f.u), n(f.n), w(f.w);
    const LD R = tor.majorRadius, r = tor.minorRadius;
    const V oc = o - V(tor.center);
    const auto local = [&](const V& p) { return V(glm::dot(p, u), glm::dot(p, n), glm::dot(p, w)); };
    const auto g = [&](LD t) {
      const V q = local(oc + t * e);
      const LD rho = std::sqrt(q.x * q.x + q.z * q.z);
      return (rho - R) * (rho - R) + q.y * q.y - r * r;
    };
    const LD a = glm::dot(e, e), b = glm::dot(oc, e), c = glm::dot(oc, oc) - (R + r) * (R + r);
    const LD disc = b * b - a * c;
    if (disc < 0) return;
    const LD t0 = std::max<LD>((-b - std::sqrt(disc)) / a, 0), t1 = (-b + std::sqrt(disc)) / a;
    if (!(t0 < t1)) return;
    constexpr int kSteps = 4096;
    const LD step = (t1 - t0) / kSteps, near = 4 * 2 * r * step * std::sqrt(a);  // |grad g| <= 2r near the surface
    LD ta = t0, ga = g(ta), gPrev = ga;
    bool tangent = false;
    for (int i = 1; i <= kSteps; ++i) {
      const LD tb = t0 + (t1 - t0) * i / kSteps, gb = g(tb);
      if ((ga < 0) != (gb < 0)) {
        LD lo = ta, hi = tb, glo = ga;
        for (int k = 0; k < 80; ++k) {
          const LD mid = (lo + hi) / 2, gm = g(mid);
          if ((gm < 0) == (glo < 0))
            lo = mid, glo = gm;
          else
            hi = mid;
        }
        const LD t = (lo + hi) / 2;
        const V q = local(oc + t * e);
        const V ring = R * glm::normalize(V(q.x, 0, q.z));
        const V nLocal = q - ring;
        const V nObject = nLocal.x * u + nLocal.y * n + nLocal.z * w;
        // Entering the tube (g from + to -) is the front; a crossing near a tangent is ambiguous.
        add(out, object, d, t, ga > 0, !tangent && std::abs(ga - gb) > near, toWorldNormal(nObject));
        tangent = false;
      } else if (i > 1 && std::abs(ga) < std::abs(gPrev) && std::abs(ga) <= std::abs(gb) && std::abs(ga) < near) {
        tangent = true;  // a dip towards 0 between samples: there may be two crossings we missed
        add(out, object, d, ta, true, false, V(0, 0, 1));  // stands for them, never certain
      }
      gPrev = ga, ta = tb, ga = gb;
    }
  }

  const scene::Scene& scene_;
  V eye_, forward_;
  std::vector<Placed> placed_;
};

}  // namespace valo::reference::oracle
