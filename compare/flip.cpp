#include "compare/flip.hpp"

#include "compare/flip_math.hpp"
#include "compare/vec8.hpp"
#include "scene/error.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

using flipmath::cubeRoot;
using flipmath::powPositive;

// Constants of the HPG 2020 paper: colour-difference exponent q_c and remapping (p_c, p_t),
// feature width w (degrees) and exponent q_f.
constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kW = 0.082f, kQf = 0.5f;
static_assert(kQf == 0.5f, "the feature difference's exponent is taken as a square root");
// Contrast sensitivity functions as sums of Gaussians in the frequency domain, per channel of
// YyCxCz (achromatic, red-green, blue-yellow): a1, b1, a2, b2 (paper, section 4.1).
constexpr std::array<float, 3> kA1 = {1.0f, 1.0f, 34.1f}, kB1 = {0.0047f, 0.0053f, 0.04f};
constexpr std::array<float, 3> kA2 = {0.0f, 0.0f, 13.5f}, kB2 = {1e-5f, 1e-5f, 0.025f};
constexpr float kPi = 3.14159265358979f;

// Linear sRGB (BT.709 primaries, D65) to CIE XYZ (IEC 61966-2-1), and its inverse.
constexpr std::array<float, 9> kXyzFromRgb = {0.4123908f, 0.3575843f, 0.1804808f, 0.2126390f, 0.7151687f,
                                              0.0721923f, 0.0193308f, 0.1191948f, 0.9505322f};
constexpr std::array<float, 9> kRgbFromXyz = {3.2409699f, -1.5373832f, -0.4986108f, -0.9692436f, 1.8759675f,
                                              0.0415551f, 0.0556301f,  -0.2039770f, 1.0569715f};
// The reference white: XYZ of RGB (1, 1, 1).
constexpr float kWhiteX = 0.4123908f + 0.3575843f + 0.1804808f;
constexpr float kWhiteZ = 0.0193308f + 0.1191948f + 0.9505322f;
// The per-pixel stages multiply by the reciprocals of their constant divisors (a division costs
// ten multiplications' time; the results differ in the last bit).

struct Xyz {
  float x, y, z;
};
// Linear RGB to XYZ relative to the white (Y's white is 1).
inline Xyz xyzOverWhite(float r, float g, float b) {
  constexpr float toX = 1.0f / kWhiteX, toZ = 1.0f / kWhiteZ;
  return {(kXyzFromRgb[0] * r + kXyzFromRgb[1] * g + kXyzFromRgb[2] * b) * toX,
          kXyzFromRgb[3] * r + kXyzFromRgb[4] * g + kXyzFromRgb[5] * b,
          (kXyzFromRgb[6] * r + kXyzFromRgb[7] * g + kXyzFromRgb[8] * b) * toZ};
}

// CIELAB's f(t) (CIE 15:2004).
inline float labF(float t) {
  constexpr float d = 6.0f / 29.0f;
  const float root = cubeRoot(std::max(t, d * d * d));  // both branches computed: no control flow, so it vectorizes
  return t > d * d * d ? root : t * (1.0f / (3.0f * d * d)) + 4.0f / 29.0f;
}

struct LabHunt {
  float l, a, b;
};
// Linear RGB in [0, 1] to CIELAB with the Hunt adjustment of the chroma (a, b scaled by 0.01 L).
inline LabHunt labHunt(float r, float g, float b) {
  const Xyz c = xyzOverWhite(r, g, b);
  const float fx = labF(c.x), fy = labF(c.y), fz = labF(c.z);
  const float l = 116.0f * fy - 16.0f;
  return {l, 0.01f * l * (500.0f * (fx - fy)), 0.01f * l * (200.0f * (fy - fz))};
}

// HyAB distance (Abasi, Amani Tehran, Fairchild 2020): |ΔL| + ‖Δ(a, b)‖.
inline float hyab(const LabHunt& p, const LabHunt& q) {
  return std::fabs(p.l - q.l) + std::sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - q.b));
}

// A 1-D filter of even or odd symmetry, kept as its half: the weight of tap i is half[|i|], or
// for an odd filter sign(i) · half[|i|]. Every FLIP filter is one or the other, so the two taps
// at ±i are added (or subtracted) before they are weighted: a quarter less arithmetic.
struct Kernel {
  std::vector<float> half;  // half[0]: the centre (0 for an odd filter)
  bool odd = false;
};

struct Filters {
  int radius = 0;          // the widest filter's
  Kernel y, cx, cz1, cz2;  // spatial (CSF) filters; Cz is a sum of two separable terms
  Kernel g, dg, ddg;       // feature filters: Gaussian and its first and second derivative
};

Kernel folded(const std::vector<float>& taps, bool odd) {
  return {std::vector<float>(taps.begin() + std::ptrdiff_t(taps.size() / 2), taps.end()), odd};
}

Filters makeFilters(float ppd) {
  const float maxB = std::max({kB1[0], kB1[1], kB1[2], kB2[0], kB2[1], kB2[2]});
  const int spatialRadius = int(std::ceil(3.0f * std::sqrt(maxB / (2.0f * kPi * kPi)) * ppd));
  const int n = 2 * spatialRadius + 1;
  auto gauss = [](float x2, float a, float b) { return a * std::sqrt(kPi / b) * std::exp(-kPi * kPi * x2 / b); };
  // sqrt of the amplitude: the 2-D term is the product of two such 1-D filters.
  auto gaussRoot = [](float x2, float a, float b) {
    return std::sqrt(a * std::sqrt(kPi / b)) * std::exp(-kPi * kPi * x2 / b);
  };
  std::vector<float> y, cx, cz1, cz2;
  float sy = 0, scx = 0, s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const float x = float(i - spatialRadius) / ppd, x2 = x * x;
    y.push_back(gauss(x2, kA1[0], kB1[0]));
    cx.push_back(gauss(x2, kA1[1], kB1[1]));
    cz1.push_back(gaussRoot(x2, kA1[2], kB1[2]));
    cz2.push_back(gaussRoot(x2, kA2[2], kB2[2]));
    sy += y.back(), scx += cx.back(), s1 += cz1.back(), s2 += cz2.back();
  }
  const float cz = 1.0f / std::sqrt(s1 * s1 + s2 * s2);  // the 2-D sum of both terms is then 1
  for (int i = 0; i < n; ++i) y[i] /= sy, cx[i] /= scx, cz1[i] *= cz, cz2[i] *= cz;

  const float sigma = 0.5f * kW * ppd;
  const int featureRadius = int(std::ceil(3.0f * sigma));
  std::vector<float> g, dg, ddg;
  float gs = 0, lobe = 0, ddPos = 0, ddNeg = 0;
  for (int i = -featureRadius; i <= featureRadius; ++i) {
    const float x = float(i), gi = std::exp(-(x * x) / (2.0f * sigma * sigma));
    g.push_back(gi), dg.push_back(-x * gi), ddg.push_back((x * x / (sigma * sigma) - 1.0f) * gi);
    gs += gi;
    if (i < 0) lobe += dg.back();
    (ddg.back() > 0 ? ddPos : ddNeg) += std::fabs(ddg.back());
  }
  // The Gaussian sums to 1; the positive and the negative lobes of each derivative to ±1 (the
  // first derivative's two lobes are mirror images: one sum serves both, and it stays odd).
  for (std::size_t i = 0; i < g.size(); ++i) {
    g[i] /= gs;
    dg[i] /= lobe;
    ddg[i] /= ddg[i] > 0 ? ddPos : ddNeg;
  }
  Filters f;
  f.radius = std::max(spatialRadius, featureRadius);
  f.y = folded(y, false), f.cx = folded(cx, false), f.cz1 = folded(cz1, false), f.cz2 = folded(cz2, false);
  f.g = folded(g, false), f.dg = folded(dg, true), f.ddg = folded(ddg, false);
  return f;
}

// The filters' columns, Columns: one register of floats for the level the loops run at, F8 or
// F16 (scene/isa.hpp, registerBytes). The width changes no result: each column sums the same
// taps in order.
template <class Columns>
constexpr int kColumns = int(sizeof(Columns) / sizeof(float));

// out[x] = Σ_{i=−r..r} weight(i) · at(i)[x] for x in [0, n): at(i) is tap i's row (the input
// shifted by i for the horizontal pass, image row y + i for the vertical one).
// kColumns columns at a time are summed over every tap in a register and stored once (summing
// tap by tap over the whole row instead is bound by loading and storing the partial sums).
template <class Columns, bool Odd, class At>
void filterRow(const std::vector<float>& half, At at, int n, float* __restrict out) {
  const int r = int(half.size()) - 1;
  auto pair = [](auto a, auto b) {
    if constexpr (Odd)
      return a - b;
    else
      return a + b;
  };
  auto centre = [&](auto v) { return Odd ? decltype(v){} : half[0] * v; };
  const auto loadColumns = [](const float* p) { return loadLanes<Columns>(p); };
  int x = 0;
  constexpr int C = kColumns<Columns>;
  for (; x + 4 * C <= n; x += 4 * C) {  // four independent sums hide the adds' latency
    const float* c = at(0) + x;
    Columns s0 = centre(loadColumns(c)), s1 = centre(loadColumns(c + C)), s2 = centre(loadColumns(c + 2 * C)),
            s3 = centre(loadColumns(c + 3 * C));
    for (int i = 1; i <= r; ++i) {
      const float* p = at(i) + x;
      const float* q = at(-i) + x;
      const float k = half[std::size_t(i)];
      s0 += k * pair(loadColumns(p), loadColumns(q)), s1 += k * pair(loadColumns(p + C), loadColumns(q + C));
      s2 += k * pair(loadColumns(p + 2 * C), loadColumns(q + 2 * C));
      s3 += k * pair(loadColumns(p + 3 * C), loadColumns(q + 3 * C));
    }
    std::memcpy(out + x, &s0, sizeof s0), std::memcpy(out + x + C, &s1, sizeof s1);
    std::memcpy(out + x + 2 * C, &s2, sizeof s2), std::memcpy(out + x + 3 * C, &s3, sizeof s3);
  }
  for (; x + C <= n; x += C) {
    Columns s = centre(loadColumns(at(0) + x));
    for (int i = 1; i <= r; ++i) s += half[std::size_t(i)] * pair(loadColumns(at(i) + x), loadColumns(at(-i) + x));
    std::memcpy(out + x, &s, sizeof s);
  }
  for (; x < n; ++x) {
    float s = centre(at(0)[x]);
    for (int i = 1; i <= r; ++i) s += half[std::size_t(i)] * pair(at(i)[x], at(-i)[x]);
    out[x] = s;
  }
}

template <class Columns, class At>
void filter(const Kernel& k, At at, int n, float* out) {
  if (k.odd)
    filterRow<Columns, true>(k.half, at, n, out);
  else
    filterRow<Columns, false>(k.half, at, n, out);
}

// FLIP is evaluated in tiles of rows × columns whose filtered rows stay in L2: 7 planes of
// (64 + 2 × 10) rows of 128 columns for each image, 600 KB (whole-width bands of rows spilled
// to L3 and spent half their time waiting on it).
constexpr int kTileRows = 64, kTileColumns = 128;

// A tile's working memory, kept per thread and reused across tiles and exposures (allocating
// and zeroing it per tile cost more than the filtering).
struct TileBuffers {
  struct Image {
    std::vector<float> y, cx, cz1, cz2, d, dd, g;              // horizontal pass: [row][n]
    std::vector<float> fy, fcx, fcz1, fcz2, dx, ddx, dy, ddy;  // vertical pass of one row
    std::vector<float> l, a, b, edge, point;                   // per-pixel values of one row
  };
  std::array<Image, 2> image;
  std::vector<float> yPad, cxPad, czPad, grey;
  std::vector<const float*> rows;
  void size(std::size_t tileRows, int n, int radius) {
    for (Image& i : image) {
      for (auto* v : {&i.y, &i.cx, &i.cz1, &i.cz2, &i.d, &i.dd, &i.g}) v->resize(tileRows * n);
      for (auto* v :
           {&i.fy, &i.fcx, &i.fcz1, &i.fcz2, &i.dx, &i.ddx, &i.dy, &i.ddy, &i.l, &i.a, &i.b, &i.edge, &i.point})
        v->resize(std::size_t(n));
    }
    for (auto* v : {&yPad, &cxPad, &czPad, &grey}) v->resize(std::size_t(n + 2 * radius));
    rows.resize(std::size_t(2 * radius + 1));
  }
};
using Buffers = tbb::enumerable_thread_specific<TileBuffers>;

// Linear RGB, each value passed through `input`, to YyCxCz and normalized luminance, n pixels.
template <class Input>
void toOpponent(const float* __restrict red, const float* __restrict green, const float* __restrict blue,
                const Input& input, int n, float* __restrict yy, float* __restrict cx, float* __restrict cz,
                float* __restrict grey) {
  for (int i = 0; i < n; ++i) {
    const Xyz c = xyzOverWhite(input(red[i]), input(green[i]), input(blue[i]));
    yy[i] = 116.0f * c.y - 16.0f;
    cx[i] = 500.0f * (c.x - c.y);
    cz[i] = 200.0f * (c.y - c.z);
    grey[i] = c.y;  // (Yy + 16) / 116: luminance normalized to [0, 1]
  }
}

// The horizontal pass of one image row: YyCxCz (padded by clamping to the edge), then the four
// CSF filters and the three feature filters on normalized luminance.
// Only the columns [x0, x0 + n) are filtered; inputs beyond the image are clamped to its edge.
template <class Columns, class Input>
void horizontal(const std::array<const float*, 3>& rgb, const Input& input, int w, int x0, int n, int row,
                const Filters& f, TileBuffers& buffers, TileBuffers::Image& out, std::size_t offset) {
  const int R = f.radius;
  const std::size_t base = std::size_t(row) * w;
  float* yPad = buffers.yPad.data();
  float* cxPad = buffers.cxPad.data();
  float* czPad = buffers.czPad.data();
  float* grey = buffers.grey.data();
  auto put = [&](int i, int p, int count) {
    toOpponent(rgb[0] + base + p, rgb[1] + base + p, rgb[2] + base + p, input, count, yPad + i, cxPad + i, czPad + i,
               grey + i);
  };
  // Padded positions i read column x0 − R + i: clamped on the left, direct, clamped on the right.
  const int total = n + 2 * R, left = std::clamp(R - x0, 0, total), right = std::clamp(w - x0 + R, left, total);
  for (int i = 0; i < left; ++i) put(i, 0, 1);
  put(left, x0 - R + left, right - left);
  for (int i = right; i < total; ++i) put(i, w - 1, 1);
  auto shifted = [R](const float* pad) { return [c = pad + R](int i) { return c + i; }; };
  filter<Columns>(f.y, shifted(yPad), n, out.y.data() + offset);
  filter<Columns>(f.cx, shifted(cxPad), n, out.cx.data() + offset);
  filter<Columns>(f.cz1, shifted(czPad), n, out.cz1.data() + offset);
  filter<Columns>(f.cz2, shifted(czPad), n, out.cz2.data() + offset);
  filter<Columns>(f.dg, shifted(grey), n, out.d.data() + offset);
  filter<Columns>(f.ddg, shifted(grey), n, out.dd.data() + offset);
  filter<Columns>(f.g, shifted(grey), n, out.g.data() + offset);
}

// The vertical pass of output row y: rows (stride n) hold image rows from `first` on; rows
// beyond the image are clamped to its edge.
template <class Columns>
void vertical(const std::vector<float>& rows, const Kernel& k, int y, int h, int first, int n,
              std::vector<const float*>& src, std::vector<float>& out) {
  const int r = int(k.half.size()) - 1;
  for (int i = -r; i <= r; ++i)
    src[std::size_t(i + r)] = rows.data() + std::size_t(std::clamp(y + i, 0, h - 1) - first) * n;
  filter<Columns>(
      k, [tap = src.data() + r](int i) { return tap[i]; }, n, out.data());
}

// The per-pixel stages of a row, each a loop over restrict-qualified rows so that it vectorizes.

// Filtered YyCxCz back to linear RGB, clamped to the displayable range, then to Hunt-adjusted L*a*b*.
void toLab(const float* __restrict fy, const float* __restrict fcx, const float* __restrict fcz1,
           const float* __restrict fcz2, float* __restrict l, float* __restrict a, float* __restrict b, int w) {
  for (int x = 0; x < w; ++x) {
    const float yy = (fy[x] + 16.0f) * (1.0f / 116.0f);
    const float xx = (yy + fcx[x] * (1.0f / 500.0f)) * kWhiteX;
    const float zz = (yy - (fcz1[x] + fcz2[x]) * (1.0f / 200.0f)) * kWhiteZ;
    const float r = std::clamp(kRgbFromXyz[0] * xx + kRgbFromXyz[1] * yy + kRgbFromXyz[2] * zz, 0.0f, 1.0f);
    const float g = std::clamp(kRgbFromXyz[3] * xx + kRgbFromXyz[4] * yy + kRgbFromXyz[5] * zz, 0.0f, 1.0f);
    const float bl = std::clamp(kRgbFromXyz[6] * xx + kRgbFromXyz[7] * yy + kRgbFromXyz[8] * zz, 0.0f, 1.0f);
    const LabHunt lab = labHunt(r, g, bl);
    l[x] = lab.l, a[x] = lab.a, b[x] = lab.b;
  }
}

void magnitudes(const float* __restrict u, const float* __restrict v, float* __restrict out, int w) {
  for (int x = 0; x < w; ++x) out[x] = std::sqrt(u[x] * u[x] + v[x] * v[x]);
}

struct PixelRow {
  const float* __restrict l;
  const float* __restrict a;
  const float* __restrict b;
  const float* __restrict edge;
  const float* __restrict point;
};

// ΔE_c (HyAB, compressed by q_c and remapped so that p_c · cmax maps to p_t), ΔE_f, and the
// FLIP error ΔE_c^(1 − ΔE_f) (paper, sections 4.1–4.3).
void combine(PixelRow p, PixelRow q, float cmax, bool keepMax, int w, float* __restrict out) {
  const float pccmax = kPc * cmax;
  for (int x = 0; x < w; ++x) {
    const float e = std::fabs(p.l[x] - q.l[x]) +
                    std::sqrt((p.a[x] - q.a[x]) * (p.a[x] - q.a[x]) + (p.b[x] - q.b[x]) * (p.b[x] - q.b[x]));
    float c = powPositive(e, kQc);
    c = c < pccmax ? c * (kPt / pccmax) : kPt + (c - pccmax) / (cmax - pccmax) * (1.0f - kPt);
    const float feature =
        std::sqrt(std::max(std::fabs(p.edge[x] - q.edge[x]), std::fabs(p.point[x] - q.point[x])) * 0.70710678f);
    const float flip = powPositive(std::min(c, 1.0f), 1.0f - std::min(feature, 1.0f));
    out[x] = std::max(keepMax ? out[x] : 0.0f, flip);
  }
}

// LDR-FLIP of two linear RGB images, each value passed through `input` (clamping to [0, 1], or
// exposing and tone mapping for HDR-FLIP) as it is read. Each pixel's error is written to `error`,
// or with `keepMax` the larger of it and the value there.
//
// A pixel whose filter windows (radius f.radius) hold the same inputs in both images has error 0
// exactly: identical filtered colours and features. `differing[y]` is the column range where row
// y differs; each band of kTileRows rows evaluates only the columns within f.radius of a
// difference in its rows and their neighbours (for an object on a black background, most of the
// image is skipped), in tiles of at most kTileColumns columns.
template <class Input>
void ldrFlip(const std::array<std::array<const float*, 3>, 2>& rgb, const Input& input, int w, int h, const Filters& f,
             const std::vector<std::pair<int, int>>& differing, Buffers& buffers, bool keepMax, float* error) {
  // The colour difference's maximum: between pure green and pure blue (paper, section 4.1).
  const float cmax = std::pow(hyab(labHunt(0, 1, 0), labHunt(0, 0, 1)), kQc);
  const int bands = (h + kTileRows - 1) / kTileRows;
  std::vector<std::pair<int, int>> columns(static_cast<std::size_t>(bands));
  tbb::parallel_for(0, bands, [&](int band) {
    const int y0 = band * kTileRows, y1 = std::min(h, y0 + kTileRows);
    int lo = w, hi = 0;
    for (int y = std::max(0, y0 - f.radius); y < std::min(h, y1 + f.radius); ++y)
      lo = std::min(lo, differing[std::size_t(y)].first), hi = std::max(hi, differing[std::size_t(y)].second);
    const int x0 = std::max(0, lo - f.radius), x1 = std::max(x0, std::min(w, hi + f.radius));
    columns[std::size_t(band)] = {x0, x1};
    if (!keepMax)
      for (int y = y0; y < y1; ++y) {
        float* row = error + std::size_t(y) * w;
        std::fill(row, row + x0, 0.0f);
        std::fill(row + x1, row + w, 0.0f);
      }
  });
  struct Tile {
    int band, x0, n;
  };
  std::vector<Tile> tiles;
  for (int band = 0; band < bands; ++band) {
    const auto [x0, x1] = columns[std::size_t(band)];
    const int strips = (x1 - x0 + kTileColumns - 1) / kTileColumns;
    const int width = strips > 0 ? ((x1 - x0 + strips - 1) / strips + 15) / 16 * 16 : 0;  // equal, whole vectors
    for (int x = x0; x < x1; x += width) tiles.push_back({band, x, std::min(width, x1 - x)});
  }
  const auto tile = [&]<class Columns>(std::size_t t) {
    const auto [band, x0, n] = tiles[t];
    const int y0 = band * kTileRows, y1 = std::min(h, y0 + kTileRows);
    const int first = std::max(0, y0 - f.radius), last = std::min(h, y1 + f.radius);
    TileBuffers& buf = buffers.local();
    buf.size(std::size_t(last - first), n, f.radius);
    for (int i = 0; i < 2; ++i)
      for (int row = first; row < last; ++row)
        horizontal<Columns>(rgb[i], input, w, x0, n, row, f, buf, buf.image[i], std::size_t(row - first) * n);
    for (int y = y0; y < y1; ++y) {
      for (TileBuffers::Image& im : buf.image) {
        vertical<Columns>(im.y, f.y, y, h, first, n, buf.rows, im.fy);
        vertical<Columns>(im.cx, f.cx, y, h, first, n, buf.rows, im.fcx);
        vertical<Columns>(im.cz1, f.cz1, y, h, first, n, buf.rows, im.fcz1);
        vertical<Columns>(im.cz2, f.cz2, y, h, first, n, buf.rows, im.fcz2);
        vertical<Columns>(im.d, f.g, y, h, first, n, buf.rows, im.dx);
        vertical<Columns>(im.dd, f.g, y, h, first, n, buf.rows, im.ddx);
        vertical<Columns>(im.g, f.dg, y, h, first, n, buf.rows, im.dy);
        vertical<Columns>(im.g, f.ddg, y, h, first, n, buf.rows, im.ddy);
        toLab(im.fy.data(), im.fcx.data(), im.fcz1.data(), im.fcz2.data(), im.l.data(), im.a.data(), im.b.data(), n);
        magnitudes(im.dx.data(), im.dy.data(), im.edge.data(), n);
        magnitudes(im.ddx.data(), im.ddy.data(), im.point.data(), n);
      }
      const TileBuffers::Image& p = buf.image[0];
      const TileBuffers::Image& q = buf.image[1];
      combine({p.l.data(), p.a.data(), p.b.data(), p.edge.data(), p.point.data()},
              {q.l.data(), q.a.data(), q.b.data(), q.edge.data(), q.point.data()}, cmax, keepMax, n,
              error + std::size_t(y) * w + x0);
    }
  };
  parallelForInRegisters<F8, F16>(tiles.size(), tile);
}

// Narkowicz's fit of the ACES filmic curve, with HDR-FLIP's 0.6 pre-exposure folded in:
// (a x² + b x) / (c x² + d x + e).
constexpr float kAcesA = 0.6f * 0.6f * 2.51f, kAcesB = 0.6f * 0.03f;
constexpr float kAcesC = 0.6f * 0.6f * 2.43f, kAcesD = 0.6f * 0.59f, kAcesE = 0.14f;
// The curve reaches 1 at x ≈ 12.07 (the larger root of (a − c) x² + (b − d) x − e) and the result
// is clamped to [0, 1], so x is first limited to 64: the same value, and x² can no longer
// overflow float (from about 1.8e19 on, inf/inf made every bright pixel NaN and FLIP ~0).
constexpr float kAcesSaturated = 64.0f;
inline float aces(float x) {
  x = std::min(x, kAcesSaturated);
  return (x * x * kAcesA + x * kAcesB) / (x * x * kAcesC + x * kAcesD + kAcesE);
}

// The automatic exposure range of HDR-FLIP (Eurographics 2021, section 5): from the exposure
// that maps the reference's brightest luminance to the tone curve's 0.85 up to the one that maps
// its median there.
void automaticExposures(const ImagePair& pair, FlipResult& result) {
  // x with aces(x) = 0.85: the larger root of (a − t c) x² + (b − t d) x − t e = 0.
  const double t = 0.85, qa = kAcesA - t * kAcesC, qb = kAcesB - t * kAcesD, qc = -t * kAcesE;
  const double xMax = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);  // qa > 0
  const float* lum = pair.plane(false, Channel::Y);
  const float* lumTest = pair.plane(true, Channel::Y);
  // One allocation, for the largest gather: growing the vector copied its values at every
  // doubling, into fresh pages each time.
  std::vector<float> values;
  values.reserve(pair.pixels());
  // The kept values and their upper median (as FLIP's tool), 0 where none is kept.
  auto median = [&](const float* plane, auto keep) {
    values.clear();
    for (std::size_t p = 0; p < pair.pixels(); ++p)
      if (std::isfinite(plane[p]) && keep(p, plane[p])) values.push_back(plane[p]);
    if (values.empty()) return 0.0;
    const auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);
    std::nth_element(values.begin(), mid, values.end());
    return double(*mid);
  };
  const auto positive = [](std::size_t, float v) { return v > 0; };
  double med = median(lum, [&](std::size_t p, float) { return pair.referenceCovers(p); });
  result.exposureSource = pair.coverage(false) ? "reference's covered pixels (A > 0)" : "all reference pixels";
  if (med <= 0) {
    med = median(lum, positive);
    result.exposureSource = "reference pixels of non-zero luminance";
  }
  if (values.empty()) {
    med = median(lumTest, positive);
    result.exposureSource = "test pixels of non-zero luminance (the reference is black)";
  }
  if (values.empty()) {
    result.startExposure = result.stopExposure = 0;
    result.exposureSource = "none (both images are black)";
    return;
  }
  const double max = *std::max_element(values.begin(), values.end());
  result.startExposure = std::log2(xMax / max);
  result.stopExposure = std::log2(xMax / med);
}

}  // namespace

FlipResult flip(const ImagePair& pair, const FlipOptions& options) {
  const int w = pair.width(), h = pair.height();
  FlipResult result;
  result.pixelsPerDegree = options.pixelsPerDegree;
  result.hdr = options.mode == FlipMode::Hdr || (options.mode == FlipMode::Auto && !pair.display());
  result.error = scene::BigArray<float>(pair.pixels());  // ldrFlip writes every pixel
  const Filters filters = makeFilters(float(options.pixelsPerDegree));
  Buffers buffers;
  std::array<std::array<const float*, 3>, 2> rgb;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 3; ++c) rgb[i][c] = pair.plane(i == 1, Channel(c));
  // Where each row differs between the images, bit for bit (non-finite pixels are NaN in the map
  // whatever their neighbourhood, below).
  std::vector<std::pair<int, int>> differing(static_cast<std::size_t>(h));
  tbb::parallel_for(0, h, [&](int y) {
    int lo = w, hi = 0;
    for (int c = 0; c < 3; ++c) {
      const float* a = rgb[0][c] + std::size_t(y) * w;
      const float* b = rgb[1][c] + std::size_t(y) * w;
      int x = 0;
      while (x < lo && std::memcmp(a + x, b + x, sizeof(float)) == 0) ++x;
      lo = std::min(lo, x);
      int e = w;
      while (e > std::max(hi, lo) && std::memcmp(a + e - 1, b + e - 1, sizeof(float)) == 0) --e;
      hi = std::max(hi, e);
    }
    differing[std::size_t(y)] = {lo, std::max(lo, hi)};
  });
  // NaN and Inf enter the filters as 0; those pixels are NaN in the error map (below).
  auto finite = [](float v) { return std::isfinite(v) ? v : 0.0f; };
  if (!result.hdr) {
    ldrFlip(
        rgb, [&](float v) { return std::clamp(finite(v), 0.0f, 1.0f); }, w, h, filters, differing, buffers, false,
        result.error.data());
  } else {
    if (options.exposures) {
      result.startExposure = options.exposures->first, result.stopExposure = options.exposures->second;
      result.exposureSource = "explicit";
    } else {
      automaticExposures(pair, result);
    }
    // Each exposure scales the images by 2^e in float: beyond float's normal range the scale
    // would be 0 or inf and the images black or white whatever their difference.
    for (double e : {result.startExposure, result.stopExposure})
      if (!(std::abs(e) <= 126))
        throw scene::InputError(
            fmt::format("HDR-FLIP: exposure {:g} stops (range {:g}:{:g}, from the {}) is beyond float's "
                        "range of scales (2^-126..2^126); give --flip-exposures",
                        e, result.startExposure, result.stopExposure, result.exposureSource));
    result.exposureCount = options.exposureCount > 0
                               ? options.exposureCount
                               : std::max(2, int(std::ceil(result.stopExposure - result.startExposure)));
    for (int k = 0; k < result.exposureCount; ++k) {
      const double e = result.startExposure +
                       k * (result.stopExposure - result.startExposure) / std::max(1, result.exposureCount - 1);
      const float scale = float(std::exp2(e));
      ldrFlip(
          rgb, [&](float v) { return std::clamp(aces(std::max(0.0f, finite(v) * scale)), 0.0f, 1.0f); }, w, h, filters,
          differing, buffers, k > 0, result.error.data());
    }
  }
  for (int i = 0; i < 2 && !pair.finite(); ++i)
    for (int c = 0; c < 3; ++c) {
      const float* src = pair.plane(i == 1, Channel(c));
      for (std::size_t p = 0; p < pair.pixels(); ++p)
        if (!std::isfinite(src[p])) result.error[p] = std::numeric_limits<float>::quiet_NaN();
    }
  return result;
}

}  // namespace valo::compare
