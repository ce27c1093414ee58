#include "realtime/rasterizer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "realtime/clipper.hpp"
#include "realtime/fixed_point.hpp"
#include "realtime/lanes.hpp"
#include "realtime/reversed_depth.hpp"
#include "scene/frame_channels.hpp"
#include "scene/isa.hpp"
#include "scene/lighting_kernel.hpp"

namespace valo::realtime {
namespace {

using Clock = std::chrono::steady_clock;
using scene::LightingTerms;
using Terms = LightingTerms<float>;
using Channel = scene::FrameChannel;

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

constexpr int kTile = 64;  // screen tiles of 64 x 64 pixels
// Setup tests triangles of up to this many candidate pixels for covering one of their centres;
// at 1M triangles it covers none for 45% of them (a quarter of the triangles that reach setup).
// Boxes of up to 6 (with 2 x 2 and 2 x 3, 22-24% empty) cost setup what they saved raster.
constexpr int kSmallCandidates = 3;
static_assert(kTile % kLanes == 0);
// A tile's rows are padded by one SIMD span, so a span starting at its last pixel stays in its row.
constexpr int kTileRow = kTile + kLanes;
constexpr std::uint32_t kPrefetch = 8;   // triangles ahead in a tile's bin
constexpr std::size_t kChunk = 1 << 14;  // triangles per setup task; bins keep chunk order
// Guard band: vertices up to this many viewports away need no clipping (x, y <= G w in clip
// space); at 16384 px images it keeps fixed-point coordinates below 2^36 and edge products below 2^63.
constexpr double kGuardBand = 64;

// A vertex after the viewport transform (GL 4.6 §13.8.1, with valo's row flip: row 0 at the top),
// computed once per vertex rather than once per triangle around it, with its outcode.
struct ScreenVertex {
  double x, y;  // window coordinates, unsnapped
  double z;     // window depth
  double invW;  // 1 / w_clip
  // Bits 0-5: outside x > w, x < -w, y > w, y < -w, z > w, z < -w; bit 6: needs clipping (in
  // front of the near plane, or beyond the guard band), and then the coordinates are not used.
  std::uint8_t outcode;
};
constexpr std::uint8_t kOutside = 0x3f, kNeedsClip = 0x40;

ScreenVertex toScreen(const glm::dvec4& clip, double width, double height, const ReversedDepth& depth) {
  ScreenVertex v;
  v.invW = 1.0 / clip.w;
  v.x = (clip.x * v.invW + 1) * 0.5 * width;
  v.y = (1 - clip.y * v.invW) * 0.5 * height;
  v.z = depth.window(v.invW);
  v.outcode = 0;
  for (int axis = 0; axis < 3; ++axis)
    v.outcode |= std::uint8_t((clip[axis] > clip.w) << (2 * axis) | (clip[axis] < -clip.w) << (2 * axis + 1));
  if (clip.z < -clip.w || std::abs(clip.x) > kGuardBand * clip.w || std::abs(clip.y) > kGuardBand * clip.w)
    v.outcode |= kNeedsClip;
  return v;
}

// A triangle after clipping, culling and snapping, oriented so its edge functions are positive
// inside.
// Attributes are interpolated from the unsnapped vertices through plane equations set up in
// double relative to the triangle's first candidate pixel (x0, y0), so that evaluating them in
// float at a pixel costs no precision to the size of the image coordinates.
struct SetupTriangle {
  FixedPoint v[3];
  int x0, y0, x1, y1;            // candidate pixels (inclusive)
  glm::vec3 lambda0;             // screen-space barycentrics at the centre of pixel (x0, y0)
  glm::vec3 lambdaDx, lambdaDy;  // their change per pixel
  float z0, zDx, zDy;            // window depth, likewise (linear in the image, GL 4.6 §14.6.1)
  float invW[3];                 // 1 / w_clip per vertex
  std::uint32_t object, triangle;
  // Each setup vertex in barycentrics of the original triangle: three values in the chunk for a
  // clipped triangle; null where the vertices are the original's, in their order or, `swapped`,
  // with the last two exchanged. Setup writes and shading reads every triangle, so what only a
  // few need is kept apart (on a 1M-triangle frame setup is most of the time).
  bool swapped = false;
  const glm::vec3* bary = nullptr;

  // Setup orients front faces (negative area) by swapping their last two vertices.
  bool front() const { return swapped; }
};

struct ObjectDraw {
  scene::Mesh mesh;  // world space
  Shading shading;   // its technique (objectShading)
  scene::Visibility visibility;
  scene::MaterialT<float> material;
  LaneMaterial lane{material};
  glm::vec3 kd;
  // Per frame: the vertices on screen, and the lighting terms the technique needs.
  mutable std::vector<ScreenVertex> screen;
  mutable std::vector<glm::vec3> vertexColour;  // Gouraud: each vertex's lit colour, as a vertex shader outputs it
  mutable std::vector<Terms> vertexTerms;       // and its lighting terms, for the AOVs
  // Two-sided lighting of back faces: the same with the normal flipped (GL's back colour).
  mutable std::vector<glm::vec3> vertexBackColour;
  mutable std::vector<Terms> vertexBackTerms;
  mutable std::vector<Terms> faceTerms;  // flat: per triangle, at its centroid with the face normal
};

// What setup produced for one chunk of one object's triangles.
// The tiles a triangle's candidate pixels touch (inclusive).
struct TileRange {
  std::uint16_t x0, y0, x1, y1;
};

struct Chunk {
  std::vector<SetupTriangle> triangles;
  std::vector<glm::vec3> bary;              // clipped triangles' SetupTriangle::bary, three each
  std::vector<std::uint32_t> clippedIndex;  // the triangles they belong to
  std::vector<TileRange> tiles;             // per triangle: binning reads these, not the triangles
  std::vector<std::uint32_t> binStart;      // CSR over tiles: binTriangles[binStart[t] .. binStart[t + 1]]
  std::vector<std::uint32_t> binTriangles;
  std::size_t backCulled = 0, frustumCulled = 0, clipped = 0;
};

// A span laid over the candidate pixels of a triangle w < kLanes pixels wide: lane l is column
// l % w and row l / w of them.
struct NarrowLayout {
  std::int32_t column[kLanes], row[kLanes];
};
constexpr std::array<NarrowLayout, kLanes> kNarrowLayouts = [] {
  std::array<NarrowLayout, kLanes> layouts{};
  for (int w = 1; w < kLanes; ++w)
    for (int l = 0; l < kLanes; ++l) layouts[std::size_t(w)].column[l] = l % w, layouts[std::size_t(w)].row[l] = l / w;
  return layouts;
}();

// Whether a triangle covers one of the centres of its w x h candidate pixels from (x0, y0): its
// edge functions there, with the raster stage's exact integers and top-left rule, stepped by
// addition.
bool coversACentre(const FixedPoint (&v)[3], int x0, int y0, int w, int h) {
  const Edge e[3] = {Edge::between(v[1], v[2]), Edge::between(v[2], v[0]), Edge::between(v[0], v[1])};
  std::int64_t row[3];
  for (int k = 0; k < 3; ++k) row[k] = e[k].at(pixelCentre(x0), pixelCentre(y0)) + e[k].bias;
  bool covered = false;
  for (int y = 0; y < h;
       ++y, row[0] += e[0].B * kSubpixel, row[1] += e[1].B * kSubpixel, row[2] += e[2].B * kSubpixel) {
    std::int64_t at[3] = {row[0], row[1], row[2]};
    for (int x = 0; x < w; ++x, at[0] += e[0].A * kSubpixel, at[1] += e[1].A * kSubpixel, at[2] += e[2].A * kSubpixel)
      covered |= (at[0] | at[1] | at[2]) >= 0;
  }
  return covered;
}

std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); }
std::int64_t floorDiv(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

// Edge functions in lanes: 64-bit integers hold any triangle's exactly (realtime/fixed_point.hpp),
// but AVX2 has no 64-bit multiply, arithmetic shift or conversion, and its 64-bit lanes take two
// registers per span. So a triangle whose edges are short enough takes 32-bit lanes: a row's
// value s, exact in a 64-bit scalar, is clamped to ±2^30, and its lanes' offsets from s, below
// 2^30 (kMaxEdgeStep32), keep every lane's sign the exact one's: |s| > 2^30 > |offset|.
constexpr std::int64_t kEdgeClamp32 = std::int64_t(1) << 30;
// A lane's offset from its row's s: at most kTile + kLanes pixel steps on a wide triangle's row,
// kLanes - 1 columns plus kLanes - 1 rows on a narrow one's.
constexpr std::int64_t kMaxEdgeStep32 = kEdgeClamp32 / (kSubpixel * (kTile + kLanes));
bool fitsEdgeLanes32(const Edge (&e)[3]) {
  const auto extent = [](const Edge& edge) { return std::abs(edge.A) + std::abs(edge.B); };
  return std::max({extent(e[0]), extent(e[1]), extent(e[2])}) < kMaxEdgeStep32;
}

// Rasterization of one triangle within a tile, with the edge functions in lanes of I (I32x or
// I64x): coverage by the exact edge functions, then the depth test GREATER on reversed depth.
// `visible` takes the triangle's reference in the tile, `ref` (32 bits, as the depth: one blend
// per span, where 64-bit pointers took a scalar select per lane on AVX2).
template <typename I>
[[gnu::always_inline]] inline void rasterizeTriangle(const SetupTriangle& t, std::uint32_t ref, const Edge (&e)[3],
                                                     int x0, int x1, int y0, int y1, int tx0, int ty0, int width,
                                                     float* depth, std::uint32_t* visible, std::uint32_t* writes) {
  using Int = std::remove_cvref_t<decltype(I{}[0])>;
  const I laneIndex = __builtin_convertvector(kLaneIndex, I);
  // Lanes s + offset: s clamped where lanes are 32-bit (above), exact where they are 64-bit.
  const auto lanes = [](std::int64_t s, const I& offset) {
    return offset + Int(sizeof(Int) == 8 ? s : std::clamp(s, -kEdgeClamp32, kEdgeClamp32));
  };
  const auto step = [](std::int64_t v) { return Int(v * kSubpixel); };
  if (const int w = x1 - x0 + 1; w < kLanes) {
    // Narrow triangles (most of a dense mesh's, 1.4 pixels each at 1M): their candidate pixels
    // kLanes at a time, as many rows as fit, then the covered ones through the depth test one
    // by one (a branch per candidate pixel was mostly mispredicted).
    const NarrowLayout& layout = kNarrowLayouts[std::size_t(w)];
    I32x column, row;
    std::memcpy(&column, layout.column, sizeof column), std::memcpy(&row, layout.row, sizeof row);
    const int rows = kLanes / w;
    const std::int64_t px0 = pixelCentre(x0);
    const auto ramp = [&](const Edge& edge) {
      return __builtin_convertvector(column, I) * step(edge.A) + __builtin_convertvector(row, I) * step(edge.B);
    };
    const I offsets[3] = {ramp(e[0]), ramp(e[1]), ramp(e[2])};
    for (int y = y0; y <= y1; y += rows) {
      const std::int64_t py = pixelCentre(y);
      const I inside = (laneIndex < Int(w * std::min(rows, y1 - y + 1))) &
                       (lanes(e[0].at(px0, py) + e[0].bias, offsets[0]) >= 0) &
                       (lanes(e[1].at(px0, py) + e[1].bias, offsets[1]) >= 0) &
                       (lanes(e[2].at(px0, py) + e[2].bias, offsets[2]) >= 0);
      for (unsigned bits = laneBits(inside); bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits), x = x0 + layout.column[l], yl = y + layout.row[l];
        if (writes) ++writes[std::size_t(yl) * width + x];
        const float z = (t.z0 + t.zDy * float(yl - t.y0)) + t.zDx * float(x - t.x0);
        const int p = (yl - ty0) * kTileRow + (x - tx0);
        if (z > depth[p] && z <= 1.0f) depth[p] = z, visible[p] = ref;
      }
    }
    return;
  }
  // Wider ones kLanes pixels of a row at once: edge functions in integer lanes, depth in float
  // lanes, the same arithmetic as above.
  const I span0 = I{} + step(e[0].A * kLanes), span1 = I{} + step(e[1].A * kLanes), span2 = I{} + step(e[2].A * kLanes);
  const I ramp[3] = {laneIndex * step(e[0].A), laneIndex * step(e[1].A), laneIndex * step(e[2].A)};
  for (int y = y0; y <= y1; ++y) {
    const std::int64_t py = pixelCentre(y), px0 = pixelCentre(x0);
    I w0 = lanes(e[0].at(px0, py) + e[0].bias, ramp[0]), w1 = lanes(e[1].at(px0, py) + e[1].bias, ramp[1]),
      w2 = lanes(e[2].at(px0, py) + e[2].bias, ramp[2]);
    const float zRow = t.z0 + t.zDy * float(y - t.y0);
    float* depthRow = depth + (y - ty0) * kTileRow;
    std::uint32_t* visibleRow = visible + (y - ty0) * kTileRow;
    for (int x = x0; x <= x1; x += kLanes) {
      const I inside = ((w0 | w1 | w2) >= 0) & (laneIndex <= Int(x1 - x));
      // Uncovered lanes take depth 0, which passes no test (the buffer is cleared to 0 and only
      // takes depths above it): an integer mask joined to the float tests' was built bit by bit
      // in scalar registers with AVX-512's mask registers (GCC 12).
      const F32x z =
          __builtin_convertvector(inside, I32x) ? (zRow + t.zDx * float(x - t.x0)) + t.zDx * kLaneIndexF : F32x{};
      F32x d;
      std::memcpy(&d, depthRow + (x - tx0), sizeof d);
      const I32x pass = (z > d) & (z <= 1.0f);
      if (writes)
        for (int l = 0; l < kLanes; ++l)
          if (inside[l]) ++writes[std::size_t(y) * width + x + l];  // lanes past x1 are outside the image
      d = pass ? z : d;
      std::memcpy(depthRow + (x - tx0), &d, sizeof d);
      I32x v;
      std::memcpy(&v, visibleRow + (x - tx0), sizeof v);
      v = pass ? std::int32_t(ref) : v;
      std::memcpy(visibleRow + (x - tx0), &v, sizeof v);
      w0 += span0, w1 += span1, w2 += span2;
    }
  }
}

// One triangle's barycentrics over a span: the W pixel centres from (x, y) on.
template <int W>
struct SpanWeights {
  const SetupTriangle& t;
  Floats<W> dx;  // each lane's offset from the triangle's first candidate pixel
  float dy;

  SpanWeights(const SetupTriangle& triangle, int x, int y)
      : t(triangle), dx(float(x - triangle.x0) + kLaneIndexFOf<W>), dy(float(y - triangle.y0)) {}

  // Screen-space barycentrics, from the unsnapped vertices, at the centres offset by (ox, oy).
  [[gnu::always_inline]] Vec3s<W> lambdaAt(Floats<W> ox, float oy) const {
    return Vec3s<W>{(t.lambda0.x + ox * t.lambdaDx.x) + oy * t.lambdaDy.x,
                    (t.lambda0.y + ox * t.lambdaDx.y) + oy * t.lambdaDy.y,
                    (t.lambda0.z + ox * t.lambdaDx.z) + oy * t.lambdaDy.z};
  }
  Vec3s<W> lambda() const { return lambdaAt(dx, dy); }
  // lambda_i / w_i: perspective-correct weights, unnormalized (GL 4.6 eq. 14.9).
  Vec3s<W> weighted(const Vec3s<W>& l) const { return Vec3s<W>{l.x * t.invW[0], l.y * t.invW[1], l.z * t.invW[2]}; }
  // Weights of the setup vertices as weights of the original triangle's vertices.
  Vec3s<W> originalOf(const Vec3s<W>& l) const {
    if (t.bary)
      return splat<float, W>(t.bary[0]) * l.x + splat<float, W>(t.bary[1]) * l.y + splat<float, W>(t.bary[2]) * l.z;
    return t.swapped ? Vec3s<W>{l.x, l.z, l.y} : l;
  }
};

// Wireframe (the thesis' figure 1): k_d on pixels within half a pixel of one of the original
// triangle's edges (beta_i = 0), the background elsewhere. `beta` sums to `betaSum`.
template <bool Perspective, int W>
Vec3s<W> wireframeColour(const SpanWeights<W>& weights, const Vec3s<W>& beta, Floats<W> betaSum, const glm::vec3& kd,
                         const glm::vec3& background) {
  const auto betaAt = [&](float ox, float oy) {
    Vec3s<W> lo = weights.lambdaAt(weights.dx + ox, weights.dy + oy);
    if constexpr (Perspective) {
      lo = weights.weighted(lo);
      lo = lo / (lo.x + lo.y + lo.z);
    }
    return weights.originalOf(lo);
  };
  const Vec3s<W> b = beta / betaSum, gx = betaAt(1, 0) - b, gy = betaAt(0, 1) - b;
  Floats<W> distance = Floats<W>{} + INFINITY;
  for (int i = 0; i < W; ++i)
    for (int k = 0; k < 3; ++k) {
      const float g = std::max(1e-20f, std::hypot(component(gx, k)[i], component(gy, k)[i]));
      distance[i] = std::min(distance[i], component(b, k)[i] / g);
    }
  return select(distance < 0.5f, splat<float, W>(kd), splat<float, W>(background));
}

// W pixels of colour and coverage, streamed kLanes at a time (scene::streamPixels): false where
// nothing was written. Each group starts 4 kLanes floats after the last, as aligned as the first.
template <int W>
[[gnu::always_inline]] inline bool streamSpan(float* out, const Vec3s<W>& colour, const Floats<W>& alpha) {
  if constexpr (W == kLanes) {
    return streamPixels(out, colour.x, colour.y, colour.z, alpha);
  } else {
    static_assert(W == 2 * kLanes);
    const auto low = [](auto v) { return __builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7); };
    const auto high = [](auto v) { return __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15); };
    return streamPixels(out, low(colour.x), low(colour.y), low(colour.z), low(alpha)) &&
           streamPixels(out + 4 * kLanes, high(colour.x), high(colour.y), high(colour.z), high(alpha));
  }
}

// Lanes 0 .. count - 1 into a row of pixels from `out` on: streamed where they are a whole span of
// colour and coverage only, else channel by channel (scene/frame_channels.hpp).
// The values are apart, not in one struct: GCC keeps a struct of this size in memory through the
// passes that build it (7% of a flat frame's shade stage).
template <int W>
[[gnu::always_inline]] inline void writeSpan(int count, bool aov, float* out, int stride, const Vec3s<W>& colour,
                                             const Floats<W>& alpha, const Vec3s<W>& normal, const Floats<W>& viewDepth,
                                             const Floats<W>& object, const TermsOf<W>& terms) {
  if (stride == 4 && count == W && streamSpan(out, colour, alpha)) return;
  for (int i = 0; i < count; ++i) {
    float* px = out + std::size_t(i) * stride;
    const auto put = [&](Channel first, const Vec3s<W>& c) {
      px[offset(first)] = c.x[i], px[offset(first) + 1] = c.y[i], px[offset(first) + 2] = c.z[i];
    };
    put(Channel::R, colour);
    px[offset(Channel::A)] = alpha[i];
    if (!aov) continue;
    px[offset(Channel::Z)] = viewDepth[i];
    put(Channel::NX, normal);
    px[offset(Channel::Id)] = object[i];
    put(Channel::AmbientR, terms.ambient);
    put(Channel::DiffuseR, terms.diffuse);
    put(Channel::SpecularR, terms.specular);
  }
}

}  // namespace

struct Rasterizer::Impl {
  scene::Scene scene;
  RasterOptions options;
  Shading shading;          // the kernels drawn with: options.shading, or the objects' one technique
  bool renormalize = true;  // Phong's interpolated normal (scene/variants.hpp)
  int width, height, tilesX, tilesY;
  scene::LightingFeatures features;
  scene::PreparedLights<float> lights;
  scene::Camera::PrimaryRays rays;  // Phong's view vector without point lights
  std::vector<ObjectDraw> objects;
  std::unique_ptr<tbb::task_arena> arena;
  scene::Isa isa = scene::kernelIsa();  // what the parallel loops' bodies run at (scene/isa.hpp)

  void vertexStage() const;
  // Per frame, kept between frames so that their storage is reused: a fresh 1M-triangle frame
  // would spend more time in page faults than in setup.
  mutable std::vector<Chunk> chunks;

  void setupChunk(std::uint32_t object, std::size_t first, std::size_t last, Chunk& chunk) const;
  // One triangle of three screen vertices (`bary`: their barycentrics in the original triangle,
  // null when they are its own) oriented, culled, given its candidate pixels and plane equations,
  // and its tiles counted. Inlined into setupChunk's loop (GCC otherwise calls it, with its state
  // on the stack).
  [[gnu::always_inline]] inline void emitTriangle(const ObjectDraw& o, const ScreenVertex* const (&screen)[3],
                                                  const glm::dvec3* bary, std::uint32_t object, std::uint32_t triangle,
                                                  Chunk& chunk) const;
  // A triangle crossing the near plane or the guard band: clipped (realtime/clipper.hpp), its
  // polygon emitted as a fan.
  void emitClipped(const ObjectDraw& o, std::uint32_t object, std::uint32_t triangle, const glm::dmat4& clipFromWorld,
                   const ReversedDepth& depth, Chunk& chunk) const;
  // Binning: each of the chunk's triangles into every tile its candidate pixels touch, in
  // submission order, from the counts emitTriangle left in binStart.
  void binChunk(Chunk& chunk) const;
  // Flat: the lighting of the chunk's triangles (those that survived culling), once per
  // triangle at its centroid with the face normal (docs/design.md, "Shading techniques"), kLanes at a time.
  template <typename Kernel>
  void lightFaces(const ObjectDraw& o, const Chunk& chunk) const;
  template <Shading S, bool Perspective, typename Kernel, int W>
  void drawTile(int tile, scene::Image& image, std::uint32_t* writes, double& rasterMs, double& shadeMs) const;
  template <Shading S, bool Perspective, typename Kernel, int W>
  void shadeSpan(const std::uint32_t* visible, const SetupTriangle* const* triangles, int count, int x, int y,
                 float* out, int stride) const;
  // Phong: per-pixel lighting (scene/lighting_lanes.hpp) of the covered lanes, once per object
  // among them (one, but at an object's silhouette). Without `position`, V is the pixel's view ray.
  template <bool kPosition, typename Kernel, int W>
  void lightSpan(int x, int y, const Ints<W>& covered, const Ints<W>& objectIndex, const Vec3s<W>& position,
                 const Vec3s<W>& interpolated, Vec3s<W>& colour, TermsOf<W>& terms) const;
};

Rasterizer::Rasterizer(const scene::Scene& s, const RasterOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.scene = scene::sceneForFrame(s, options.width, options.height, options.lighting);
  m.options = options;
  m.width = m.scene.camera.width;
  m.height = m.scene.camera.height;
  m.tilesX = (m.width + kTile - 1) / kTile;
  m.tilesY = (m.height + kTile - 1) / kTile;
  m.features = scene::LightingFeatures::select(m.scene, options.specialize);
  m.renormalize = m.scene.variants.phongNormal == scene::PhongNormal::Renormalized;
  m.lights = scene::PreparedLights<float>::of(m.scene);
  m.rays = m.scene.camera.primaryRays();
  m.arena =
      options.threads > 0 ? std::make_unique<tbb::task_arena>(options.threads) : std::make_unique<tbb::task_arena>();
  m.objects.resize(m.scene.objects.size());
  m.arena->execute([&] {
    tbb::parallel_for(std::size_t(0), m.scene.objects.size(), [&](std::size_t i) {
      const scene::Object& object = m.scene.objects[i];
      m.objects[i].mesh = scene::objectMesh(object, options.segments);
      m.objects[i].visibility = object.visibility;
      m.objects[i].material = object.material.cast<float>();
      m.objects[i].lane = LaneMaterial(m.objects[i].material);
      m.objects[i].kd = glm::vec3(object.material.kd);
      m.objects[i].shading = objectShading(options.shading, object.shading);
    });
  });
  // A frame whose objects share one technique is drawn with that technique's kernels; the
  // Scene kernels choose per triangle.
  m.shading = options.shading;
  if (m.shading == Shading::Scene && !m.objects.empty() &&
      std::all_of(m.objects.begin(), m.objects.end(),
                  [&](const ObjectDraw& o) { return o.shading == m.objects.front().shading; }))
    m.shading = m.objects.front().shading;
}

Rasterizer::~Rasterizer() = default;

void Rasterizer::Impl::vertexStage() const {
  // Geometry stage: clip-space positions in double (then snapped), and the per-vertex (Gouraud)
  // or per-face (flat) lighting in float, as a vertex shader would.
  const glm::dmat4 clipFromWorld = scene.camera.clipFromWorld();
  const glm::vec3 eye(scene.camera.position);
  for (const ObjectDraw& o : objects) {
    const scene::Mesh& mesh = o.mesh;
    o.screen.resize(mesh.vertexCount());
    const ReversedDepth depth = ReversedDepth::of(scene.camera);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.vertexCount(), 4096), [&](const auto& r) {
      scene::runAt(isa, [&] {
        for (std::size_t v = r.begin(); v < r.end(); ++v)
          o.screen[v] = toScreen(clipFromWorld * glm::dvec4(glm::dvec3(mesh.positions[v]), 1.0), width, height, depth);
      });
    });
    scene::dispatchLighting(features, [&](auto kernel) {
      using Kernel = decltype(kernel);
      if (o.shading == Shading::Flat) o.faceTerms.resize(mesh.triangleCount());  // lit by setup: lightFaces
      if (o.shading != Shading::Gouraud) return;
      // kLanes vertices at a time, with the per-pixel stage's lane kernel (scene/lighting_lanes.hpp);
      // with two-sided lighting where back faces are drawn, also with the normal flipped.
      const bool back = o.visibility.twoSided && o.visibility.cull != scene::CullMode::Back;
      o.vertexColour.resize(mesh.vertexCount());
      o.vertexTerms.resize(options.aov ? mesh.vertexCount() : 0);
      o.vertexBackColour.resize(back ? mesh.vertexCount() : 0);
      o.vertexBackTerms.resize(back && options.aov ? mesh.vertexCount() : 0);
      const Vec3x eyeLanes = splat(eye);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, mesh.vertexCount(), 4096), [&](const auto& r) {
        scene::runAt(isa, [&] {
          for (std::size_t v0 = r.begin(); v0 < r.end(); v0 += kLanes) {
            const int count = int(std::min<std::size_t>(kLanes, r.end() - v0));
            Vec3x P, N;
            for (int l = 0; l < kLanes; ++l) {
              const std::size_t v = v0 + std::size_t(std::min(l, count - 1));
              for (int c = 0; c < 3; ++c)
                component(P, c)[l] = mesh.positions[v][c], component(N, c)[l] = mesh.normals[v][c];
            }
            const auto store = [&](const TermsX& t, std::vector<glm::vec3>& colours, std::vector<Terms>& terms) {
              const Vec3x colour = t.ambient + t.diffuse + t.specular;
              for (int l = 0; l < count; ++l) {
                colours[v0 + std::size_t(l)] = {colour.x[l], colour.y[l], colour.z[l]};
                if (options.aov)
                  terms[v0 + std::size_t(l)] = {{t.ambient.x[l], t.ambient.y[l], t.ambient.z[l]},
                                                {t.diffuse.x[l], t.diffuse.y[l], t.diffuse.z[l]},
                                                {t.specular.x[l], t.specular.y[l], t.specular.z[l]}};
              }
            };
            const Vec3x unitN = normalize(N), toEye = normalize(eyeLanes - P);
            store(shadeLanes<Kernel>(lights, o.lane, P, unitN, toEye), o.vertexColour, o.vertexTerms);
            if (back)
              store(shadeLanes<Kernel>(lights, o.lane, P, -unitN, toEye), o.vertexBackColour, o.vertexBackTerms);
          }
        });
      });
    });
  }
}

template <typename Kernel>
void Rasterizer::Impl::lightFaces(const ObjectDraw& o, const Chunk& chunk) const {
  const Vec3x eye = splat(glm::vec3(scene.camera.position));
  const scene::Mesh& mesh = o.mesh;
  for (std::size_t next = 0; next < chunk.triangles.size();) {
    std::uint32_t triangles[kLanes];
    I32x flip{};  // two-sided lighting of a back face: the face normal flipped
    int n = 0;
    for (; n < kLanes && next < chunk.triangles.size(); ++next) {
      const SetupTriangle& st = chunk.triangles[next];
      if (n == 0 || triangles[n - 1] != st.triangle) {  // a clipped triangle's pieces are adjacent
        flip[n] = -int(o.visibility.twoSided && !st.front());
        triangles[n++] = st.triangle;
      }
    }
    // The corners, or under the provoking variant the first corner and its normal only.
    const bool provoking = scene.variants.flatNormal == scene::FlatNormal::Provoking;
    Vec3x a, b{}, c{}, na{};
    for (int l = 0; l < kLanes; ++l) {
      const glm::uvec3 tri = mesh.triangles[triangles[std::min(l, n - 1)]];
      for (int k = 0; k < 3; ++k) {
        component(a, k)[l] = mesh.positions[tri.x][k];
        if (provoking)
          component(na, k)[l] = mesh.normals[tri.x][k];
        else
          component(b, k)[l] = mesh.positions[tri.y][k], component(c, k)[l] = mesh.positions[tri.z][k];
      }
    }
    Vec3x N, P;
    if (provoking) {
      N = na, P = a;  // the first vertex's lighting, as GL's `flat` passes it on
    } else {
      // glm's cross, length and normalize, lane by lane.
      const Vec3x e1 = b - a, e2 = c - a;
      const Vec3x cross{e1.y * e2.z - e2.y * e1.z, e1.z * e2.x - e2.z * e1.x, e1.x * e2.y - e2.x * e1.y};
      const F32x length = scene::sqrtLanes(dot(cross, cross));
      N = select(length > 0.0f, cross * (1.0f / length), Vec3x{});
      P = (a + b + c) / (F32x{} + 3.0f);
    }
    N = select(flip, -N, N);
    const TermsX t = shadeLanes<Kernel>(lights, o.lane, P, N, normalize(eye - P));
    for (int l = 0; l < n; ++l)
      o.faceTerms[triangles[l]] = {{t.ambient.x[l], t.ambient.y[l], t.ambient.z[l]},
                                   {t.diffuse.x[l], t.diffuse.y[l], t.diffuse.z[l]},
                                   {t.specular.x[l], t.specular.y[l], t.specular.z[l]}};
  }
}

// Pixels whose centre (i + 0.5) * 256 lies in the snapped triangle's bounds, within the image.
// False where there are none, or where a small triangle covers none of them: it is dropped before
// its plane equations and binning.
[[gnu::always_inline]] inline bool candidatePixels(SetupTriangle& t, int width, int height) {
  const std::int64_t minX = std::min({t.v[0].x, t.v[1].x, t.v[2].x}), maxX = std::max({t.v[0].x, t.v[1].x, t.v[2].x});
  const std::int64_t minY = std::min({t.v[0].y, t.v[1].y, t.v[2].y}), maxY = std::max({t.v[0].y, t.v[1].y, t.v[2].y});
  t.x0 = int(std::max<std::int64_t>(0, ceilDiv(minX - kSubpixel / 2, kSubpixel)));
  t.x1 = int(std::min<std::int64_t>(width - 1, floorDiv(maxX - kSubpixel / 2, kSubpixel)));
  t.y0 = int(std::max<std::int64_t>(0, ceilDiv(minY - kSubpixel / 2, kSubpixel)));
  t.y1 = int(std::min<std::int64_t>(height - 1, floorDiv(maxY - kSubpixel / 2, kSubpixel)));
  if (t.x0 > t.x1 || t.y0 > t.y1) return false;
  const int w = t.x1 - t.x0 + 1, h = t.y1 - t.y0 + 1;
  return w * h > kSmallCandidates || coversACentre(t.v, t.x0, t.y0, w, h);
}

// Plane equations in double, relative to the centre of pixel (x0, y0): lambda_i is the edge
// function opposite vertex i over twice the area (of the unsnapped triangle at sx, sy), and window
// depth their combination. False for a triangle of no area.
[[gnu::always_inline]] inline bool planeEquations(SetupTriangle& t, const double (&sx)[3], const double (&sy)[3],
                                                  const double (&z)[3]) {
  const double cx = t.x0 + 0.5, cy = t.y0 + 0.5;
  const auto edgeAt = [&](int a, int b, double x, double y) {
    return (sx[b] - sx[a]) * (y - sy[a]) - (sy[b] - sy[a]) * (x - sx[a]);
  };
  const double area2 = edgeAt(0, 1, sx[2], sy[2]);
  if (!(area2 != 0)) return false;
  const int next[3] = {1, 2, 0}, prev[3] = {2, 0, 1};
  const double inverseArea = 1.0 / area2;  // one division: setup is most of a 1M-triangle frame
  double z0 = 0, zDx = 0, zDy = 0;
  for (int k = 0; k < 3; ++k) {
    const int a = next[k], b = prev[k];
    const double l0 = edgeAt(a, b, cx, cy) * inverseArea, lx = -(sy[b] - sy[a]) * inverseArea,
                 ly = (sx[b] - sx[a]) * inverseArea;
    t.lambda0[k] = float(l0), t.lambdaDx[k] = float(lx), t.lambdaDy[k] = float(ly);
    z0 += z[k] * l0, zDx += z[k] * lx, zDy += z[k] * ly;
  }
  t.z0 = float(z0), t.zDx = float(zDx), t.zDy = float(zDy);
  return true;
}

void Rasterizer::Impl::emitTriangle(const ObjectDraw& o, const ScreenVertex* const (&screen)[3], const glm::dvec3* bary,
                                    std::uint32_t object, std::uint32_t triangle, Chunk& chunk) const {
  SetupTriangle t;
  glm::vec3 clippedBary[3];
  double sx[3], sy[3], z[3];
  for (int k = 0; k < 3; ++k) {
    sx[k] = screen[k]->x, sy[k] = screen[k]->y, z[k] = screen[k]->z;
    t.v[k] = {snap(sx[k]), snap(sy[k])};
    t.invW[k] = float(screen[k]->invW);
    if (bary) clippedBary[k] = glm::vec3(bary[k]);
  }
  const std::int64_t area = doubleArea(t.v[0], t.v[1], t.v[2]);
  if (area == 0) return ++chunk.frustumCulled, void();  // covers no pixel centre
  // Counter-clockwise front faces (seen with y up) have negative area in y-down coordinates. The
  // object's cull mode drops one side (scene/visibility.hpp), as glCullFace does.
  const bool front = area < 0;
  if (o.visibility.cull == scene::CullMode::Back ? !front : o.visibility.cull == scene::CullMode::Front && front)
    return ++chunk.backCulled, void();
  if (area < 0) {  // orient positive-inside: swap the last two vertices with all their data
    std::swap(t.v[1], t.v[2]);
    std::swap(sx[1], sx[2]), std::swap(sy[1], sy[2]), std::swap(z[1], z[2]);
    std::swap(t.invW[1], t.invW[2]);
    std::swap(clippedBary[1], clippedBary[2]);
    t.swapped = true;
  }
  if (!candidatePixels(t, width, height) || !planeEquations(t, sx, sy, z)) return ++chunk.frustumCulled, void();
  t.object = object;
  t.triangle = triangle;
  if (bary) {
    chunk.clippedIndex.push_back(std::uint32_t(chunk.triangles.size()));
    chunk.bary.insert(chunk.bary.end(), clippedBary, clippedBary + 3);
  }
  chunk.triangles.push_back(t);
  // Binning counts each triangle's tiles as it is emitted, while it is in cache.
  const TileRange range = {std::uint16_t(t.x0 / kTile), std::uint16_t(t.y0 / kTile), std::uint16_t(t.x1 / kTile),
                           std::uint16_t(t.y1 / kTile)};
  chunk.tiles.push_back(range);
  for (int ty = range.y0; ty <= range.y1; ++ty)
    for (int tx = range.x0; tx <= range.x1; ++tx) ++chunk.binStart[std::size_t(ty) * tilesX + tx + 1];
}

void Rasterizer::Impl::emitClipped(const ObjectDraw& o, std::uint32_t object, std::uint32_t triangle,
                                   const glm::dmat4& clipFromWorld, const ReversedDepth& depth, Chunk& chunk) const {
  ++chunk.clipped;
  const glm::uvec3 tri = o.mesh.triangles[triangle];
  const auto clipOf = [&](std::uint32_t vertex) {
    return clipFromWorld * glm::dvec4(glm::dvec3(o.mesh.positions[vertex]), 1.0);
  };
  const ClipPolygon poly = clipTriangle(clipOf(tri.x), clipOf(tri.y), clipOf(tri.z), kGuardBand);
  ScreenVertex corners[ClipPolygon::kMax];
  for (int k = 0; k < poly.count; ++k) corners[k] = toScreen(poly.v[k].clip, width, height, depth);
  for (int k = 1; k + 1 < poly.count; ++k) {
    const glm::dvec3 bary[3] = {poly.v[0].bary, poly.v[k].bary, poly.v[k + 1].bary};
    emitTriangle(o, {&corners[0], &corners[k], &corners[k + 1]}, bary, object, triangle, chunk);
  }
}

void Rasterizer::Impl::binChunk(Chunk& chunk) const {
  const std::size_t tiles = std::size_t(tilesX) * tilesY;
  for (std::size_t i = 0; i < tiles; ++i) chunk.binStart[i + 1] += chunk.binStart[i];
  chunk.binTriangles.resize(chunk.binStart.back());
  std::vector<std::uint32_t> fill(chunk.binStart.begin(), chunk.binStart.end() - 1);
  for (std::uint32_t i = 0; i < chunk.tiles.size(); ++i) {
    const TileRange& range = chunk.tiles[i];
    for (int ty = range.y0; ty <= range.y1; ++ty)
      for (int tx = range.x0; tx <= range.x1; ++tx) chunk.binTriangles[fill[std::size_t(ty) * tilesX + tx]++] = i;
  }
}

void Rasterizer::Impl::setupChunk(std::uint32_t object, std::size_t first, std::size_t last, Chunk& chunk) const {
  const ObjectDraw& o = objects[object];
  chunk.triangles.clear();
  chunk.tiles.clear();
  chunk.bary.clear();
  chunk.clippedIndex.clear();
  chunk.binStart.assign(std::size_t(tilesX) * tilesY + 1, 0);
  chunk.backCulled = chunk.frustumCulled = chunk.clipped = 0;
  const ReversedDepth depth = ReversedDepth::of(scene.camera);
  const glm::dmat4 clipFromWorld = scene.camera.clipFromWorld();
  for (std::size_t i = first; i < last; ++i) {
    const glm::uvec3 tri = o.mesh.triangles[i];
    const ScreenVertex* const v[3] = {&o.screen[tri.x], &o.screen[tri.y], &o.screen[tri.z]};
    const auto triangle = static_cast<std::uint32_t>(i);
    // Outside one plane of the view volume with all three vertices: nothing to draw.
    if (v[0]->outcode & v[1]->outcode & v[2]->outcode & kOutside)
      ++chunk.frustumCulled;
    else if ((v[0]->outcode | v[1]->outcode | v[2]->outcode) & kNeedsClip)
      emitClipped(o, object, triangle, clipFromWorld, depth, chunk);
    else
      emitTriangle(o, v, nullptr, object, triangle, chunk);
  }
  if (o.shading == Shading::Flat)
    scene::dispatchLighting(features, [&](auto kernel) { lightFaces<decltype(kernel)>(o, chunk); });
  // Now that chunk.bary no longer grows.
  for (std::size_t i = 0; i < chunk.clippedIndex.size(); ++i)
    chunk.triangles[chunk.clippedIndex[i]].bary = &chunk.bary[3 * i];
  binChunk(chunk);
}

template <Shading S, bool Perspective, typename Kernel, int W>
void Rasterizer::Impl::drawTile(int tile, scene::Image& image, std::uint32_t* writes, double& rasterMs,
                                double& shadeMs) const {
  const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
  const int tx1 = std::min(width, tx0 + kTile) - 1, ty1 = std::min(height, ty0 + kTile) - 1;
  constexpr int kRow = kTileRow;
  alignas(64) float depth[kTile * kRow];
  // Each pixel's visible triangle as its reference in the tile: 0 for none, else 1 + its place
  // among the tile's binned triangles, whose setups `triangles` holds in that order.
  alignas(64) std::uint32_t visible[kTile * kRow];
  thread_local std::vector<const SetupTriangle*> tileTriangles;
  // A tile no triangle touches (half of the benchmarks' frames) is only written as background,
  // every row from the same empty row.
  alignas(64) static constexpr std::uint32_t kNoneVisible[kRow] = {};
  std::size_t binned = 0;
  for (const Chunk& chunk : chunks) binned += chunk.binStart[tile + 1] - chunk.binStart[tile];
  const bool empty = binned == 0;
  if (!empty) {
    std::fill(depth, depth + kTile * kRow, 0.0f);  // reversed depth (realtime/reversed_depth.hpp): far is 0
    std::fill(visible, visible + kTile * kRow, 0u);
    if (tileTriangles.size() < binned) tileTriangles.resize(binned);
  }
  const SetupTriangle** const triangles = tileTriangles.data();
  std::uint32_t refs = 0;

  // Rasterization: coverage by exact edge functions, then the depth test GREATER on reversed depth.
  const auto rasterStart = Clock::now();
  for (const Chunk& chunk : chunks)
    for (std::uint32_t b = chunk.binStart[tile], end = chunk.binStart[tile + 1]; b < end; ++b) {
      // A dense mesh's triangles cover a pixel or two each, and each one's setup is a load from
      // memory: it is fetched kPrefetch triangles ahead.
      if (b + kPrefetch < end) {
        const char* ahead = reinterpret_cast<const char*>(&chunk.triangles[chunk.binTriangles[b + kPrefetch]]);
        __builtin_prefetch(ahead), __builtin_prefetch(ahead + 64);
      }
      const SetupTriangle& t = chunk.triangles[chunk.binTriangles[b]];
      triangles[refs++] = &t;
      const std::uint32_t ref = refs;
      const Edge e[3] = {Edge::between(t.v[1], t.v[2]), Edge::between(t.v[2], t.v[0]), Edge::between(t.v[0], t.v[1])};
      const int x0 = std::max(t.x0, tx0), x1 = std::min(t.x1, tx1), y0 = std::max(t.y0, ty0), y1 = std::min(t.y1, ty1);
      if (fitsEdgeLanes32(e))
        rasterizeTriangle<I32x>(t, ref, e, x0, x1, y0, y1, tx0, ty0, width, depth, visible, writes);
      else
        rasterizeTriangle<I64x>(t, ref, e, x0, x1, y0, y1, tx0, ty0, width, depth, visible, writes);
    }
  const auto shadeStart = Clock::now();
  rasterMs += std::chrono::duration<double, std::milli>(shadeStart - rasterStart).count();

  // Per-pixel stage: each visible pixel shaded once (visibility first), a span of W pixels at a
  // time, spans starting on multiples of W (streamPixels' alignment) and never crossing a tile.
  static_assert(kTile % W == 0);
  const int stride = image.channelCount();
  for (int y = ty0; y <= ty1; ++y) {
    const std::uint32_t* row = empty ? kNoneVisible : visible + (y - ty0) * kRow;
    float* out = image.row(y);
    for (int x = tx0; x <= tx1; x += W)
      shadeSpan<S, Perspective, Kernel, W>(row + (x - tx0), triangles, std::min(W, tx1 - x + 1), x, y,
                                           out + std::size_t(x) * stride, stride);
  }
  streamFence();
  shadeMs += msSince(shadeStart);
}

template <Shading S, bool Perspective, typename Kernel, int W>
void Rasterizer::Impl::shadeSpan(const std::uint32_t* visible, const SetupTriangle* const* triangles, int count, int x,
                                 int y, float* out, int stride) const {
  VALO_DCHECK(count >= 1 && count <= W && x % W == 0 && x + count <= width && y >= 0 && y < height,
              "a span is up to W pixels of one row, starting on a lane group");
  Ints<W> triangle;  // each lane's reference in the tile, 0 for the background
  std::memcpy(&triangle, visible, sizeof triangle);
  Ints<W> pending = (triangle != 0) & (kLaneIndexOf<W> < count);
  const glm::vec3 background(scene.background);
  // A span of background only (two thirds of the benchmarks' frames): its colour, nothing else.
  if (stride == 4 && count == W && laneBits(pending) == 0) {
    if (streamSpan(out, splat<float, W>(background), Floats<W>{})) return;
  }
  // Phong needs each pixel's position for point lights, and for V where it is interpolated in
  // screen space. Otherwise V is the pixel's view ray reversed: the perspective-correct position
  // lies on that ray (the reference takes V from it too), and the passes need not interpolate it.
  constexpr bool kPosition = !Perspective || Kernel::lightSet == scene::LightSet::Mixed;
  // Shading::Scene: each pass takes its object's technique; the lanes lit per pixel (Phong) and
  // those whose interpolated colour waits for weightSum (Gouraud) are kept apart.
  constexpr bool kMixed = S == Shading::Scene;
  Ints<W> phongLanes{}, gouraudLanes{};
  Vec3s<W> colour = splat<float, W>(background), normal{};
  TermsOf<W> terms;
  Floats<W> viewDepth{}, object = Floats<W>{} - 1.0f;
  Vec3s<W> position{}, interpolated{};  // Phong: each lane's P and (unnormalized) N
  Ints<W> objectIndex{};
  // Each lane's interpolation weights sum to weightSum, by which the interpolated values are
  // divided once the passes are done (once per span rather than once per triangle in it; 1 where
  // nothing is covered, so that the background's values stay as they are).
  Floats<W> weightSum = broadcast<float, W>(1.0f);
  // Once per triangle among the lanes: with broadcast triangle data, as many passes as the span
  // holds triangles (one inside a large triangle, up to W on a dense mesh).
  for (unsigned left = laneBits(pending); left != 0; left = laneBits(pending)) {
    const int first = std::countr_zero(left);
    const Ints<W> mine = pending & (triangle == triangle[first]);
    pending &= ~mine;
    const SetupTriangle& t = *triangles[triangle[first] - 1];
    const ObjectDraw& o = objects[t.object];
    const Shading technique = kMixed ? o.shading : S;  // a constant but in Scene's kernels
    const glm::uvec3 tri = o.mesh.triangles[t.triangle];
    const SpanWeights<W> weights(t, x, y);
    // Perspective-correct weights (GL 4.6 eq. 14.9): lambda_i / w_i, normalized (by weightSum,
    // after the passes). A centre covered by the snapped triangle may lie just outside the
    // unsnapped one; its weights are clamped onto the triangle (as GL's `centroid` moves a sample
    // inside) rather than extrapolated, which near a horizon, where 1/256 px spans a vast depth
    // range, would give values the surface never takes (valo stress, view-to-horizon).
    Vec3s<W> l = weights.lambda();
    l = {l.x < 0.0f ? Floats<W>{} : l.x, l.y < 0.0f ? Floats<W>{} : l.y, l.z < 0.0f ? Floats<W>{} : l.z};
    const Vec3s<W> q = Perspective ? weights.weighted(l) : l;
    const Floats<W> qs = q.x + q.y + q.z;
    weightSum = mine ? qs : weightSum;
    const Vec3s<W> beta = weights.originalOf(q);  // the original vertices' weights, also summing to qs
    const auto interpolate = [&](const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
      return splat<float, W>(a) * beta.x + splat<float, W>(b) * beta.y + splat<float, W>(c) * beta.z;
    };
    // Two-sided lighting lights a back face with its normal flipped (gl_FrontFacing false).
    const bool flip = o.visibility.twoSided && !t.front();
    Vec3s<W> n = interpolate(o.mesh.normals[tri.x], o.mesh.normals[tri.y], o.mesh.normals[tri.z]);
    if (flip) n = -n;
    TermsOf<W> tt;
    Vec3s<W> c;
    if (technique == Shading::Phong) {  // lit by lightSpan, once per object
      if constexpr (kPosition)
        position = select(mine, interpolate(o.mesh.positions[tri.x], o.mesh.positions[tri.y], o.mesh.positions[tri.z]),
                          position);
      interpolated = select(mine, n, interpolated);
      objectIndex = mine ? std::int32_t(t.object) : objectIndex;
      if constexpr (kMixed) phongLanes |= mine;
    } else if (technique == Shading::Gouraud) {
      // The vertices' colours interpolated, as GL interpolates a vertex shader's one output; the
      // terms apart only for the AOVs.
      const std::vector<glm::vec3>& colours = flip ? o.vertexBackColour : o.vertexColour;
      c = interpolate(colours[tri.x], colours[tri.y], colours[tri.z]);
      if (options.aov) {
        const std::vector<Terms>& vt = flip ? o.vertexBackTerms : o.vertexTerms;
        const Terms &a = vt[tri.x], &b = vt[tri.y], &d = vt[tri.z];
        tt = {interpolate(a.ambient, b.ambient, d.ambient), interpolate(a.diffuse, b.diffuse, d.diffuse),
              interpolate(a.specular, b.specular, d.specular)};
      }
      if constexpr (kMixed) gouraudLanes |= mine;
    } else if (technique == Shading::Flat) {
      const Terms& f = o.faceTerms[t.triangle];
      tt = {splat<float, W>(f.ambient), splat<float, W>(f.diffuse), splat<float, W>(f.specular)};
      c = tt.ambient + tt.diffuse + tt.specular;
    } else if (technique == Shading::Unlit) {
      c = splat<float, W>(o.kd);  // the thesis' figure 3
    } else {
      c = wireframeColour<Perspective>(weights, beta, qs, o.kd, background);
    }
    if (technique != Shading::Phong) colour = select(mine, c, colour);
    if (options.aov) {
      // The normal the pixel is lit with.
      Vec3s<W> shadingNormal = technique == Shading::Phong && !renormalize ? n / qs : normalize(n);
      if (technique == Shading::Flat && scene.variants.flatNormal == scene::FlatNormal::Provoking) {
        shadingNormal = splat<float, W>(flip ? -o.mesh.normals[tri.x] : o.mesh.normals[tri.x]);
      } else if (technique == Shading::Flat) {
        const glm::vec3 a = o.mesh.positions[tri.x];
        const glm::vec3 face = glm::cross(o.mesh.positions[tri.y] - a, o.mesh.positions[tri.z] - a);
        shadingNormal = splat<float, W>(glm::length(face) > 0 ? glm::normalize(flip ? -face : face) : glm::vec3(0));
      }
      normal = select(mine, shadingNormal, normal);
      if (technique != Shading::Phong) terms = select(mine, tt, terms);
      const Vec3s<W> w = weights.weighted(l);
      viewDepth = mine ? 1.0f / (w.x + w.y + w.z) : viewDepth;
      object = mine ? broadcast<float, W>(float(t.object)) : object;
    }
  }
  if constexpr ((S == Shading::Phong || kMixed) && kPosition) position = position / weightSum;
  // N: renormalized in lightSpan, or the thesis' N_I as it is.
  if constexpr (S == Shading::Phong || kMixed)
    if (!renormalize) interpolated = interpolated / weightSum;
  if constexpr (S == Shading::Gouraud) {
    colour = colour / weightSum;
    if (options.aov) terms = {terms.ambient / weightSum, terms.diffuse / weightSum, terms.specular / weightSum};
  } else if constexpr (kMixed) {
    colour = select(gouraudLanes, colour / weightSum, colour);
    if (options.aov)
      terms =
          select(gouraudLanes,
                 TermsOf<W>{terms.ambient / weightSum, terms.diffuse / weightSum, terms.specular / weightSum}, terms);
  }
  const Ints<W> covered = triangle != 0;
  const Floats<W> alpha = covered ? Floats<W>{} + 1.0f : Floats<W>{};
  if constexpr (S == Shading::Phong)
    lightSpan<kPosition, Kernel, W>(x, y, covered, objectIndex, position, interpolated, colour, terms);
  else if constexpr (kMixed)
    lightSpan<kPosition, Kernel, W>(x, y, phongLanes, objectIndex, position, interpolated, colour, terms);
  writeSpan(count, options.aov, out, stride, colour, alpha, normal, viewDepth, object, terms);
}

template <bool kPosition, typename Kernel, int W>
void Rasterizer::Impl::lightSpan(int x, int y, const Ints<W>& covered, const Ints<W>& objectIndex,
                                 const Vec3s<W>& position, const Vec3s<W>& interpolated, Vec3s<W>& colour,
                                 TermsOf<W>& terms) const {
  const Vec3s<W> N = renormalize ? normalize(interpolated) : interpolated;
  Vec3s<W> V;
  if constexpr (kPosition) {
    V = normalize(splat<float, W>(glm::vec3(scene.camera.position)) - position);
  } else {  // -throughPixel(x + 0.5, y + 0.5) = (back - b up) - a right
    const Floats<W> a = ((float(x) + 0.5f - float(rays.halfWidth)) + kLaneIndexFOf<W>)*float(rays.scaleX);
    const double b = (rays.halfHeight - (y + 0.5)) * rays.scaleY;
    V = normalize(splat<float, W>(glm::vec3(rays.back - b * rays.up)) - splat<float, W>(glm::vec3(rays.right)) * a);
  }
  Ints<W> unlit = covered;
  for (unsigned left = laneBits(unlit); left != 0; left = laneBits(unlit)) {
    const int first = std::countr_zero(left);
    const Ints<W> mine = unlit & (objectIndex == objectIndex[first]);
    unlit &= ~mine;
    const TermsOf<W> tt = shadeLanes<Kernel>(lights, objects[std::size_t(objectIndex[first])].lane, position, N, V);
    colour = select(mine, tt.ambient + tt.diffuse + tt.specular, colour);
    terms = select(mine, tt, terms);
  }
}

RasterResult Rasterizer::render(scene::Image reuse) const {
  const std::lock_guard frame(frame_);
  const Impl& m = *impl_;
  const auto frameStart = Clock::now();
  RasterResult result;
  RasterStats& stats = result.stats;
  stats.device = fmt::format("valo soft ({})", scene::nameOf(scene::kIsaNames, m.isa));
  const std::vector<std::string> channels = scene::frameChannels(m.options.aov);
  result.image = reuse.width() == m.width && reuse.height() == m.height && reuse.channels() == channels
                     ? std::move(reuse)
                     : scene::Image(m.width, m.height, channels);
  result.image.metadata.clear();
  if (m.options.countWrites) result.writes.assign(std::size_t(m.width) * m.height, 0);

  m.arena->execute([&] {
    const auto vertexStart = Clock::now();
    m.vertexStage();
    stats.vertexMs = msSince(vertexStart);

    // Setup in parallel over chunks of each object's triangles; chunk order is submission order.
    const auto setupStart = Clock::now();
    std::vector<std::pair<std::uint32_t, std::size_t>> ranges;  // (object, first triangle)
    for (std::uint32_t i = 0; i < m.objects.size(); ++i) {
      stats.triangles += m.objects[i].mesh.triangleCount();
      for (std::size_t first = 0; first < m.objects[i].mesh.triangleCount(); first += kChunk)
        ranges.emplace_back(i, first);
    }
    std::vector<Chunk>& chunks = m.chunks;
    chunks.resize(ranges.size());
    tbb::parallel_for(std::size_t(0), ranges.size(), [&](std::size_t c) {
      const auto [object, first] = ranges[c];
      scene::runAt(m.isa, [&] {
        m.setupChunk(object, first, std::min(first + kChunk, m.objects[object].mesh.triangleCount()), chunks[c]);
      });
    });
    for (const Chunk& c : chunks) {
      stats.backCulled += c.backCulled, stats.frustumCulled += c.frustumCulled, stats.clipped += c.clipped;
      stats.drawn += c.triangles.size();
    }
    stats.setupMs = msSince(setupStart);

    // Rasterization and shading, tile by tile in parallel.
    const int tiles = m.tilesX * m.tilesY;
    stats.tiles = std::size_t(tiles);
    tbb::combinable<std::pair<double, double>> times;
    tbb::combinable<std::size_t> touched;
    const auto run = [&](auto draw) {
      tbb::parallel_for(0, tiles, [&](int tile) {
        auto& [rasterMs, shadeMs] = times.local();
        bool any = false;
        for (const Chunk& c : chunks) any |= c.binStart[tile + 1] > c.binStart[tile];
        touched.local() += any;
        scene::runAt(m.isa, [&] { draw(tile, rasterMs, shadeMs); });
      });
    };
    const bool perspective = m.options.interpolation == Interpolation::Perspective;
    std::uint32_t* writes = m.options.countWrites ? result.writes.data() : nullptr;
    const auto withShading = [&](auto shading, auto kernel) {
      constexpr Shading S = decltype(shading)::value;
      using Kernel = decltype(kernel);
      const auto spans = [&]<int W>() {
        if (perspective)
          run([&](int tile, double& r, double& s) {
            m.drawTile<S, true, Kernel, W>(tile, result.image, writes, r, s);
          });
        else
          run([&](int tile, double& r, double& s) {
            m.drawTile<S, false, Kernel, W>(tile, result.image, writes, r, s);
          });
      };
      // The per-pixel stage's spans: sixteen pixels where the build has AVX-512's registers, else
      // kLanes (scene/isa.hpp, kWideRegisters). The same values either way, each lane's arithmetic
      // being its own.
      if constexpr (scene::kWideRegisters)
        spans.template operator()<2 * kLanes>();
      else
        spans.template operator()<kLanes>();
    };
    using Unused = scene::LightingKernel<scene::LightingModel::Phong, true, true, scene::LightSet::Mixed>;
    switch (m.shading) {
      case Shading::Phong:
        scene::dispatchLighting(
            m.features, [&](auto kernel) { withShading(std::integral_constant<Shading, Shading::Phong>{}, kernel); });
        break;
      case Shading::Scene:
        scene::dispatchLighting(
            m.features, [&](auto kernel) { withShading(std::integral_constant<Shading, Shading::Scene>{}, kernel); });
        break;
      case Shading::Gouraud:
        withShading(std::integral_constant<Shading, Shading::Gouraud>{}, Unused{});
        break;
      case Shading::Flat:
        withShading(std::integral_constant<Shading, Shading::Flat>{}, Unused{});
        break;
      case Shading::Unlit:
        withShading(std::integral_constant<Shading, Shading::Unlit>{}, Unused{});
        break;
      case Shading::Wireframe:
        withShading(std::integral_constant<Shading, Shading::Wireframe>{}, Unused{});
        break;
    }
    const auto total =
        times.combine([](auto a, const auto& b) { return std::pair(a.first + b.first, a.second + b.second); });
    const double workers = m.arena->max_concurrency();
    stats.rasterMs = total.first / workers;
    stats.shadeMs = total.second / workers;
    stats.tilesTouched = touched.combine(std::plus<>());
  });
  stats.frameMs = msSince(frameStart);

  stats.explain = m.shading == Shading::Unlit || m.shading == Shading::Wireframe
                      ? std::vector<std::string>{"no lighting: " + std::string(shadingName(m.shading))}
                      : m.features.explain();
  stats.explain.push_back(
      fmt::format("shading: {}, {} interpolation", shadingName(m.shading),
                  m.options.interpolation == Interpolation::Perspective ? "perspective-correct" : "screen-linear"));
  if (m.options.shading == Shading::Scene)
    for (std::size_t i = 0; i < m.objects.size(); ++i)
      stats.explain.push_back(
          fmt::format("object '{}': {}", m.scene.objects[i].name, shadingName(m.objects[i].shading)));
  if (m.shading == Shading::Flat || m.shading == Shading::Gouraud)
    stats.explain.push_back(
        fmt::format("{}: lighting done in the geometry stage; pixels only interpolate", shadingName(m.shading)));
  stats.explain.push_back(
      fmt::format("triangles: {} submitted, {} back-face culled, {} outside the view or empty, {} clipped, {} drawn",
                  stats.triangles, stats.backCulled, stats.frustumCulled, stats.clipped, stats.drawn));
  stats.explain.push_back(fmt::format("tiles: {} of {} ({}x{} px) touched; empty tiles only cleared",
                                      stats.tilesTouched, stats.tiles, kTile, kTile));
  stats.explain.push_back("instruction set: " + scene::isaDescription(m.isa));
  stats.explain.push_back(
      fmt::format("per-pixel stage: spans of {} pixels", scene::kWideRegisters ? 2 * kLanes : kLanes));
  result.image.metadata["valo:shading"] = shadingName(m.options.shading);
  result.image.metadata["valo:lighting_model"] = scene::lightingModelName(m.scene.lightingModel);
  result.image.metadata["valo:interpolation"] =
      m.options.interpolation == Interpolation::Perspective ? "perspective" : "screen";
  if (!m.scene.file.empty()) result.image.metadata["valo:scene"] = m.scene.file.string();
  return result;
}

RasterResult rasterize(const scene::Scene& scene, const RasterOptions& options) {
  return Rasterizer(scene, options).render();
}

}  // namespace valo::realtime
