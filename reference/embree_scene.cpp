#include "reference/embree_scene.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

namespace valo::reference {
namespace {

// The intersect context handed to user-geometry callbacks: Embree's own first (as its API
// requires for extended contexts), then the double-precision rays of the call. Each ray's `id`
// is its index k in the packet (RayPacket).
struct TraceContext {
  RTCIntersectContext rtc;
  glm::dvec3 origin;
  const scene::Vec3L<double>* direction;  // RayPacket::direction
  double tMin;
  PrimaryHit* hits;
  double* analyticTMax;  // per ray: the nearest analytic hit so far (initially tMax)
  scene::Isa isa;        // the level the analytic shapes' lanes run at
};

void errorCallback(void* userPtr, RTCError, const char* message) {
  auto* last = static_cast<std::string*>(userPtr);
  if (last->empty()) *last = message ? message : "unknown Embree error";
}

// Rejects the hits on a culled side of a triangle (TriangleGeometry::cull): its side is the sign
// of d . ((b - a) x (c - a)), the ray against its counter-clockwise normal.
void cullFilter(const RTCFilterFunctionNArguments* args) {
  const auto& g = *static_cast<const TriangleGeometry*>(args->geometryUserPtr);
  const auto* ctx = reinterpret_cast<const TraceContext*>(args->context);
  const scene::Mesh& mesh = *g.mesh;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const unsigned id = RTCRayN_id(args->ray, args->N, i);
    const scene::Vec3L<double>& v = ctx->direction[id / scene::kLanes];
    const unsigned l = id % scene::kLanes;
    const glm::dvec3 d(v.x[l], v.y[l], v.z[l]);
    const glm::uvec3 t = mesh.triangles[RTCHitN_primID(args->hit, args->N, i)];
    const glm::dvec3 a(mesh.positions[t.x]), b(mesh.positions[t.y]), c(mesh.positions[t.z]);
    if (!scene::visibleSide(g.cull, glm::dot(d, glm::cross(b - a, c - a)))) args->valid[i] = 0;
  }
}

void boundsCallback(const RTCBoundsFunctionArguments* args) {
  const auto& g = *static_cast<const AnalyticGeometry*>(args->geometryUserPtr);
  // Round outwards so the float box contains the double one.
  constexpr float inf = std::numeric_limits<float>::infinity();
  RTCBounds& b = *args->bounds_o;
  b.lower_x = std::nextafter(float(g.bounds.min.x), -inf);
  b.lower_y = std::nextafter(float(g.bounds.min.y), -inf);
  b.lower_z = std::nextafter(float(g.bounds.min.z), -inf);
  b.upper_x = std::nextafter(float(g.bounds.max.x), inf);
  b.upper_y = std::nextafter(float(g.bounds.max.y), inf);
  b.upper_z = std::nextafter(float(g.bounds.max.z), inf);
}

void intersectAnalytic(const RTCIntersectFunctionNArguments* args) {
  const auto& g = *static_cast<const AnalyticGeometry*>(args->geometryUserPtr);
  auto* ctx = reinterpret_cast<TraceContext*>(args->context);
  RTCRayN* rays = RTCRayHitN_RayN(args->rayhit, args->N);
  const glm::dvec3 localOrigin = g.shape.localPoint(ctx->origin);  // rays of a call share their origin
  // kLanes rays at a time; a lane of the call's last group without a ray repeats ray 0's.
  constexpr int kLanes = scene::kLanes;
  for (unsigned first = 0; first < args->N; first += kLanes) {
    unsigned lanes[kLanes];
    unsigned active = 0;
    bool inOrder = first + kLanes <= args->N;
    for (unsigned k = 0; k < unsigned(kLanes); ++k) {
      const unsigned i = first + k < args->N ? first + k : 0;
      lanes[k] = RTCRayN_id(rays, args->N, i);
      active |= unsigned(first + k < args->N && args->valid[i] != 0) << k;
      inOrder &= lanes[k] == first + k;
    }
    if (active == 0) continue;
    scene::Vec3L<double> d;
    scene::Lanes<double> tMax;
    if (inOrder) {  // Embree passed the packet's rays as they are: one of its vectors
      d = ctx->direction[first / kLanes];
      std::memcpy(&tMax, ctx->analyticTMax + first, sizeof tMax);
    } else {
      for (int k = 0; k < kLanes; ++k) {
        const scene::Vec3L<double>& v = ctx->direction[lanes[k] / kLanes];
        const unsigned l = lanes[k] % kLanes;
        d.x[k] = v.x[l], d.y[k] = v.y[l], d.z[k] = v.z[l];
        tMax[k] = ctx->analyticTMax[lanes[k]];
      }
    }
    const LaneHits<> found = g.shape.intersect(localOrigin, d, ctx->tMin, tMax);
    const std::uint32_t hitLanes = active & scene::laneBits(found.hit);
    if (hitLanes == 0) continue;
    for (std::uint32_t rest = hitLanes; rest != 0; rest &= rest - 1) {
      const int k = std::countr_zero(rest);
      ctx->hits[lanes[k]].analyticObject = args->geomID;
      ctx->hits[lanes[k]].analyticT = found.t[k];
    }
    // Embree's hit record is left to the triangles: it keeps the nearest triangle found so far,
    // which the caller compares with the analytic hit in double. Only the ray's tfar shrinks, to
    // the analytic hit rounded up (t > tMin > 0, and the next float above a positive one is its
    // bit pattern plus one), so that no triangle nearer in double is culled by float rounding.
    // It never grows: a triangle found earlier and nearer keeps its tfar (writing the analytic
    // hit over Embree's record here once showed spheres through nearer meshes).
    const scene::Lanes<float> tfar = std::bit_cast<scene::Lanes<float>>(
        scene::LaneMask<float>(__builtin_convertvector(found.t, scene::Lanes<float>)) + 1);
    if (inOrder) {  // the call's rays first .. first + kLanes - 1 lie side by side in every array
      const auto update = [](auto* at, auto value, auto mask) {
        decltype(value) v;
        std::memcpy(&v, at, sizeof v);
        v = scene::choose(mask, value, v);
        std::memcpy(at, &v, sizeof v);
      };
      update(ctx->analyticTMax + first, found.t, scene::maskOfBits<double>(hitLanes));
      scene::Lanes<float> current;
      std::memcpy(&current, &RTCRayN_tfar(rays, args->N, first), sizeof current);
      update(&RTCRayN_tfar(rays, args->N, first), tfar, scene::maskOfBits<float>(hitLanes) & (tfar < current));
      continue;
    }
    for (std::uint32_t rest = hitLanes; rest != 0; rest &= rest - 1) {
      const int k = std::countr_zero(rest);
      ctx->analyticTMax[lanes[k]] = found.t[k];
      float& rayTfar = RTCRayN_tfar(rays, args->N, first + k);
      rayTfar = std::min(rayTfar, tfar[k]);
    }
  }
}

// Embree's callback for the analytic shapes, at the renderer's level (scene/isa.hpp): the lane
// kernels (reference/analytic_lanes.hpp) are compiled into it there.
void intersectCallback(const RTCIntersectFunctionNArguments* args) {
  scene::runAt(reinterpret_cast<TraceContext*>(args->context)->isa, [&] { intersectAnalytic(args); });
}

// A scene of at most kDirectShapes spheres and planes and nothing else is traced without
// Embree: its traversal of their boxes costs more than the closed forms it calls (the exact
// sphere's hit stage, 1.09 M rays, took 5.1 ms through Embree and takes 2.7 directly, native
// AVX-512 on 2 cores). Tori keep their boxes' culling: a quartic per ray that misses the box
// would cost more than the traversal.
constexpr std::size_t kDirectShapes = 4;

bool tracedDirectly(const std::vector<Geometry>& geometries) {
  return !geometries.empty() && geometries.size() <= kDirectShapes &&
         std::all_of(geometries.begin(), geometries.end(), [](const Geometry& g) {
           const auto* a = std::get_if<AnalyticGeometry>(&g);
           return a && !std::holds_alternative<scene::Torus>(*a->shape.shape);
         });
}

// The most Embree may use in a native build: what the build's target has.
#if defined(__AVX512F__)
constexpr const char* kNativeEmbreeIsa = nullptr;  // whatever the machine has
#elif defined(__AVX2__)
constexpr const char* kNativeEmbreeIsa = "max_isa=avx2";
#elif defined(__AVX__)
constexpr const char* kNativeEmbreeIsa = "max_isa=avx";
#else
constexpr const char* kNativeEmbreeIsa = "max_isa=sse4.2";
#endif

// Ray directions v * W .. v * W + W - 1 of the packet: a vector of it, or half of one.
template <int W>
[[gnu::always_inline]] inline scene::Vec3L<double, W> packetDirections(const RayPacket& p, int v) {
  if constexpr (W == scene::kLanes)
    return p.direction[v];
  else
    return v % 2 == 0 ? scene::lowHalf(p.direction[v / 2]) : scene::highHalf(p.direction[v / 2]);
}

// What intersectCallback records, without Embree: each shape in turn on each register of the
// packet's rays, W of them, the nearest hit in double kept (a later shape's must be nearer, as the
// callback's tMax asks). W is half of kLanes where the level's registers hold half of kLanes
// doubles (AVX2: x86-64-v3, or a native build for it, scene::kSplitLanes): joining the halves
// of each shape's hits and tMax went through memory, and a portable build's x86-64-v3 loops
// compared the lanes one at a time (docs/performance.md, "Instruction sets").
template <int W>
void traceShapes(const std::vector<Geometry>& geometries, const RayPacket& p, PrimaryHit* hits) {
  std::fill(hits, hits + RayPacket::kSize, PrimaryHit{});
  const auto shapeOf = [&](std::size_t id) -> const PlacedShape& {
    return std::get<AnalyticGeometry>(geometries[id]).shape;
  };
  std::array<glm::dvec3, kDirectShapes> origins;  // the packet's one origin, in each shape's frame
  for (std::size_t id = 0; id < geometries.size(); ++id) origins[id] = shapeOf(id).localPoint(p.origin);
  for (int v = 0; v < RayPacket::kSize / W; ++v) {
    const std::uint32_t active = (p.active >> (v * W)) & ((1u << W) - 1);
    if (active == 0) continue;
    PrimaryHit* out = hits + v * W;
    const scene::Vec3L<double, W> direction = packetDirections<W>(p, v);
    scene::Lanes<double, W> tMax = scene::broadcast<double, W>(p.tMax);
    for (std::size_t id = 0; id < geometries.size(); ++id) {
      const LaneHits<W> found = shapeOf(id).intersect(origins[id], direction, p.tMin, tMax);
      const std::uint32_t hit = active & scene::laneBits(found.hit);
      for (std::uint32_t rest = hit; rest != 0; rest &= rest - 1) {
        const int k = std::countr_zero(rest);
        out[k].analyticObject = static_cast<std::uint32_t>(id);
        out[k].analyticT = found.t[k];
      }
      tMax = scene::choose(scene::maskOfBits<double, W>(hit), found.t, tMax);
    }
  }
}

}  // namespace

struct EmbreeScene::Impl {
  std::string lastError;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<Geometry> geometries;
  bool direct = false;  // tracedDirectly
  scene::Isa isa = scene::Isa::Native;

  void check(const char* what) {
    if (!lastError.empty()) throw std::runtime_error(std::string("Embree: ") + what + ": " + lastError);
  }

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

EmbreeScene::EmbreeScene(std::vector<Geometry> geometries, scene::Isa isa) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.geometries = std::move(geometries);
  m.direct = tracedDirectly(m.geometries);
  m.isa = isa;
  // Embree's configuration string (Embree 3 API, rtcNewDevice): its ISA names. Embree picks its
  // own at run time, so a native build caps it at the level the build targets (VALO_ARCH): a
  // build for an AVX2 machine traces as it would there, on whichever machine runs it.
  const char* config = isa == scene::Isa::X86_64_V2   ? "max_isa=sse4.2"
                       : isa == scene::Isa::X86_64_V3 ? "max_isa=avx2"
                       : isa == scene::Isa::Native    ? kNativeEmbreeIsa
                                                      : nullptr;
  m.device = rtcNewDevice(config);
  if (!m.device) throw std::runtime_error("Embree: cannot create a device");
  rtcSetDeviceErrorFunction(m.device, errorCallback, &m.lastError);
  m.scene = rtcNewScene(m.device);
  // ROBUST: watertight traversal, so no ray slips between two triangles sharing an edge.
  rtcSetSceneFlags(m.scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_MEDIUM);
  for (std::size_t id = 0; id < m.geometries.size(); ++id) {
    RTCGeometry geom = nullptr;
    if (const auto* t = std::get_if<TriangleGeometry>(&m.geometries[id])) {
      const scene::Mesh& mesh = *t->mesh;
      geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
      // New buffers (Embree pads them as it needs) rather than shared ones over std::vector.
      auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                            3 * sizeof(float), mesh.positions.size()));
      auto* i = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), mesh.triangles.size()));
      if (!v || !i) m.check("geometry buffers");
      std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
      std::memcpy(i, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
      if (t->cull != CullMode::None) {
        rtcSetGeometryUserData(geom, const_cast<TriangleGeometry*>(t));
        rtcSetGeometryIntersectFilterFunction(geom, cullFilter);
      }
    } else {
      geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
      rtcSetGeometryUserPrimitiveCount(geom, 1);
      rtcSetGeometryUserData(geom, &std::get<AnalyticGeometry>(m.geometries[id]));
      rtcSetGeometryBoundsFunction(geom, boundsCallback, nullptr);
      rtcSetGeometryIntersectFunction(geom, intersectCallback);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometryByID(m.scene, geom, static_cast<unsigned>(id));
    rtcReleaseGeometry(geom);
    m.check("geometry");
  }
  rtcCommitScene(m.scene);
  m.check("BVH build");
}

EmbreeScene::~EmbreeScene() = default;

bool EmbreeScene::tracesDirectly() const { return impl_->direct; }

int EmbreeScene::nativePacketWidth() const {
  const auto native = [&](RTCDeviceProperty p) { return rtcGetDeviceProperty(impl_->device, p) != 0; };
  return native(RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED)  ? 16
         : native(RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) ? 8
                                                             : 4;
}

void EmbreeScene::trace(const RayPacket& p, PrimaryHit* hits) const {
  if (impl_->direct) {
    const scene::Isa isa = impl_->isa;
    if (isa == scene::Isa::X86_64_V3 || (isa == scene::Isa::Native && scene::kSplitLanes<scene::Lanes<double>>))
      return scene::runAt(isa, [&] { traceShapes<scene::kLanes / 2>(impl_->geometries, p, hits); });
    return scene::runAt(isa, [&] { traceShapes<scene::kLanes>(impl_->geometries, p, hits); });
  }
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[RayPacket::kSize];
  alignas(64) double analyticTMax[RayPacket::kSize];
  for (int v = 0; v < RayPacket::kVectors; ++v) {
    const auto store = [&](float* to, const scene::Lanes<double>& from) {
      const auto f = __builtin_convertvector(from, scene::Lanes<float>);
      std::memcpy(to + v * scene::kLanes, &f, sizeof f);
    };
    store(rh.ray.dir_x, p.direction[v].x);
    store(rh.ray.dir_y, p.direction[v].y);
    store(rh.ray.dir_z, p.direction[v].z);
  }
  // Whole arrays at a time, each a vector store or two (one field of every ray per iteration was
  // 14 scalar stores per ray).
  constexpr auto fill = [](auto* array, auto value) { std::fill_n(array, RayPacket::kSize, value); };
  static constexpr std::array<PrimaryHit, RayPacket::kSize> kNoHits{};
  std::copy(kNoHits.begin(), kNoHits.end(), hits);
  for (int k = 0; k < RayPacket::kSize; ++k) valid[k] = -int((p.active >> k) & 1u);
  fill(analyticTMax, p.tMax);
  fill(rh.ray.org_x, float(p.origin.x)), fill(rh.ray.org_y, float(p.origin.y)), fill(rh.ray.org_z, float(p.origin.z));
  fill(rh.ray.tnear, float(p.tMin)), fill(rh.ray.tfar, float(p.tMax));
  fill(rh.ray.time, 0.0f);
  fill(rh.ray.mask, ~0u);
  for (int k = 0; k < RayPacket::kSize; ++k) rh.ray.id[k] = static_cast<unsigned>(k);
  fill(rh.ray.flags, 0u);
  fill(rh.hit.geomID, RTC_INVALID_GEOMETRY_ID);
  fill(rh.hit.instID[0], RTC_INVALID_GEOMETRY_ID);
  TraceContext ctx{{}, p.origin, p.direction, p.tMin, hits, analyticTMax, impl_->isa};
  rtcInitIntersectContext(&ctx.rtc);
  ctx.rtc.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // primary rays of a 4x4 pixel block
  rtcIntersect16(valid, impl_->scene, &ctx.rtc, &rh);
  // Embree's coherent packet path may trace and report the lanes the valid mask leaves out (seen
  // with partial packets at the image's border), so their hits are dropped here.
  for (int k = 0; k < RayPacket::kSize; ++k) {
    if (valid[k] == 0) {
      hits[k] = PrimaryHit{};
      continue;
    }
    const unsigned g = rh.hit.geomID[k];
    if (g != RTC_INVALID_GEOMETRY_ID) {  // only triangles write Embree's hit record
      hits[k].triangleObject = g;
      hits[k].triangle = rh.hit.primID[k];
    }
  }
}

void EmbreeScene::traceSingle(const glm::dvec3& origin, const glm::dvec3& direction, double tMin, double tMax,
                              PrimaryHit& hit) const {
  RTCRayHit rh;
  rh.ray.org_x = float(origin.x), rh.ray.org_y = float(origin.y), rh.ray.org_z = float(origin.z);
  rh.ray.dir_x = float(direction.x), rh.ray.dir_y = float(direction.y), rh.ray.dir_z = float(direction.z);
  rh.ray.tnear = float(tMin), rh.ray.tfar = float(tMax);
  rh.ray.time = 0, rh.ray.mask = ~0u, rh.ray.id = 0, rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  hit = PrimaryHit{};
  double analyticTMax = tMax;
  const scene::Vec3L<double> lanes = scene::splat(direction);  // ray 0 is lane 0
  TraceContext ctx{{}, origin, &lanes, tMin, &hit, &analyticTMax, impl_->isa};
  rtcInitIntersectContext(&ctx.rtc);
  rtcIntersect1(impl_->scene, &ctx.rtc, &rh);
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    hit.triangleObject = rh.hit.geomID;
    hit.triangle = rh.hit.primID;
  }
}

}  // namespace valo::reference
