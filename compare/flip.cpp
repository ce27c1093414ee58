#include "compare/flip.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

// Constants of the HPG 2020 paper: colour-difference exponent q_c and remapping (p_c, p_t),
// feature width w (degrees) and exponent q_f.
constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kW = 0.082f, kQf = 0.5f;
static_assert(kQf == 0.5f, "the feature difference's exponent is taken as a square root");
// Contrast sensitivity functions as sums of Gaussians in the frequency domain, per channel of
// YyCxCz (achromatic, red-green, blue-yellow): a1, b1, a2, b2 (paper, section 4.1).
constexpr std::array<float, 3> kA1 = {1.0f, 1.0f, 34.1f}, kB1 = {0.0047f, 0.0053f, 0.04f};
constexpr std::array<float, 3> kA2 = {0.0f, 0.0f, 13.5f}, kB2 = {1e-5f, 1e-5f, 0.025f};
constexpr float kPi = 3.14159265358979f;

constexpr int kBand = 64;  // output rows per task (each also filters 2 × 10 rows of its neighbours)

// Linear sRGB (BT.709 primaries, D65) to CIE XYZ (IEC 61966-2-1), and its inverse.
constexpr std::array<float, 9> kXyzFromRgb = {0.4123908f, 0.3575843f, 0.1804808f, 0.2126390f, 0.7151687f,
                                              0.0721923f, 0.0193308f, 0.1191948f, 0.9505322f};
constexpr std::array<float, 9> kRgbFromXyz = {3.2409699f,  -1.5373832f, -0.4986108f, -0.9692436f, 1.8759675f,
                                              0.0415551f,  0.0556301f,  -0.2039770f, 1.0569715f};
// The reference white: XYZ of RGB (1, 1, 1).
constexpr float kWhiteX = 0.4123908f + 0.3575843f + 0.1804808f;
constexpr float kWhiteZ = 0.0193308f + 0.1191948f + 0.9505322f;

// Vectorizable cube root, log2 and exp2 (the per-pixel colour pipeline runs them 10 times per
// pixel; the C library's scalar calls would dominate). Relative error below 1e-6, tested
// against <cmath> in compare_test.
inline float cubeRoot(float x) {  // x > 0
  // First guess: a third of the exponent (Kahan's bit trick; the division in float so that
  // it vectorizes), then three Newton steps.
  const auto third = std::int32_t(float(std::bit_cast<std::int32_t>(x)) * (1.0f / 3.0f));
  float y = std::bit_cast<float>(third + 709921077);
  for (int i = 0; i < 3; ++i) y = y - (y * y * y - x) / (3.0f * y * y);
  return y;
}

inline float log2Positive(float x) {  // x normal, > 0
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  int e = int((bits >> 23) & 0xffu) - 127;
  float m = std::bit_cast<float>((bits & 0x7fffffu) | 0x3f800000u);  // [1, 2)
  const bool high = m > 1.41421356f;
  m = high ? 0.5f * m : m;
  e += high ? 1 : 0;
  // log2(m) = 2 atanh(s) / ln 2 with s = (m − 1)/(m + 1), |s| < 0.172: the series to s^9.
  const float s = (m - 1.0f) / (m + 1.0f), s2 = s * s;
  const float series = 1.0f + s2 * (1.0f / 3 + s2 * (1.0f / 5 + s2 * (1.0f / 7 + s2 * (1.0f / 9))));
  return float(e) + 2.8853900817779268f * s * series;
}

inline float exp2Of(float z) {  // z in [-126, 127]
  const float n = std::nearbyint(z);
  const float u = (z - n) * 0.6931471805599453f;  // |u| ≤ ln2 / 2: Taylor series to u^7
  const float p =
      1.0f + u * (1.0f + u * (0.5f + u * (1.0f / 6 + u * (1.0f / 24 + u * (1.0f / 120 + u * (1.0f / 720 + u / 5040))))));
  return p * std::bit_cast<float>(std::uint32_t(int(n) + 127) << 23);
}

// x^y for x ≥ 0 and y in [0, 1]: 0^y = 0 except 0^0 = 1, as std::pow.
inline float powPositive(float x, float y) {
  const float r = exp2Of(std::max(-126.0f, y * log2Positive(std::max(x, 1.17549435e-38f))));
  return x <= 1.17549435e-38f ? (y == 0.0f ? 1.0f : 0.0f) : r;
}

// CIELAB's f(t) (CIE 15:2004).
inline float labF(float t) {
  constexpr float d = 6.0f / 29.0f;
  const float root = cubeRoot(std::max(t, d * d * d));  // both branches computed: no control flow, so it vectorizes
  return t > d * d * d ? root : t / (3.0f * d * d) + 4.0f / 29.0f;
}

struct LabHunt {
  float l, a, b;
};
// Linear RGB in [0, 1] to CIELAB with the Hunt adjustment of the chroma (a, b scaled by 0.01 L).
inline LabHunt labHunt(float r, float g, float b) {
  const float x = (kXyzFromRgb[0] * r + kXyzFromRgb[1] * g + kXyzFromRgb[2] * b) / kWhiteX;
  const float y = kXyzFromRgb[3] * r + kXyzFromRgb[4] * g + kXyzFromRgb[5] * b;
  const float z = (kXyzFromRgb[6] * r + kXyzFromRgb[7] * g + kXyzFromRgb[8] * b) / kWhiteZ;
  const float fx = labF(x), fy = labF(y), fz = labF(z);
  const float l = 116.0f * fy - 16.0f;
  return {l, 0.01f * l * (500.0f * (fx - fy)), 0.01f * l * (200.0f * (fy - fz))};
}

// HyAB distance (Abasi, Amani Tehran, Fairchild 2020): |ΔL| + ‖Δ(a, b)‖.
inline float hyab(const LabHunt& p, const LabHunt& q) {
  return std::fabs(p.l - q.l) + std::sqrt((p.a - q.a) * (p.a - q.a) + (p.b - q.b) * (p.b - q.b));
}

struct Filters {
  int spatialRadius = 0, featureRadius = 0, radius = 0;
  std::vector<float> y, cx, cz1, cz2;  // spatial (CSF) filters, 1-D; Cz is a sum of two separable terms
  std::vector<float> g, dg, ddg;       // feature filters: Gaussian and its first and second derivative
};

Filters makeFilters(float ppd) {
  Filters f;
  const float maxB = std::max({kB1[0], kB1[1], kB1[2], kB2[0], kB2[1], kB2[2]});
  f.spatialRadius = int(std::ceil(3.0f * std::sqrt(maxB / (2.0f * kPi * kPi)) * ppd));
  const int n = 2 * f.spatialRadius + 1;
  auto gauss = [](float x2, float a, float b) { return a * std::sqrt(kPi / b) * std::exp(-kPi * kPi * x2 / b); };
  // sqrt of the amplitude: the 2-D term is the product of two such 1-D filters.
  auto gaussRoot = [](float x2, float a, float b) { return std::sqrt(a * std::sqrt(kPi / b)) * std::exp(-kPi * kPi * x2 / b); };
  float sy = 0, scx = 0, s1 = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const float x = float(i - f.spatialRadius) / ppd, x2 = x * x;
    f.y.push_back(gauss(x2, kA1[0], kB1[0]));
    f.cx.push_back(gauss(x2, kA1[1], kB1[1]));
    f.cz1.push_back(gaussRoot(x2, kA1[2], kB1[2]));
    f.cz2.push_back(gaussRoot(x2, kA2[2], kB2[2]));
    sy += f.y.back(), scx += f.cx.back(), s1 += f.cz1.back(), s2 += f.cz2.back();
  }
  const float cz = 1.0f / std::sqrt(s1 * s1 + s2 * s2);  // the 2-D sum of both terms is then 1
  for (int i = 0; i < n; ++i) f.y[i] /= sy, f.cx[i] /= scx, f.cz1[i] *= cz, f.cz2[i] *= cz;

  const float sigma = 0.5f * kW * ppd;
  f.featureRadius = int(std::ceil(3.0f * sigma));
  float gs = 0, dPos = 0, dNeg = 0, ddPos = 0, ddNeg = 0;
  for (int i = -f.featureRadius; i <= f.featureRadius; ++i) {
    const float x = float(i), g = std::exp(-(x * x) / (2.0f * sigma * sigma));
    const float dg = -x * g, ddg = (x * x / (sigma * sigma) - 1.0f) * g;
    f.g.push_back(g), f.dg.push_back(dg), f.ddg.push_back(ddg);
    gs += g;
    (dg > 0 ? dPos : dNeg) += std::fabs(dg);
    (ddg > 0 ? ddPos : ddNeg) += std::fabs(ddg);
  }
  // The Gaussian sums to 1; the positive and the negative lobes of each derivative to ±1.
  for (std::size_t i = 0; i < f.g.size(); ++i) {
    f.g[i] /= gs;
    f.dg[i] /= f.dg[i] > 0 ? dPos : dNeg;
    f.ddg[i] /= f.ddg[i] > 0 ? ddPos : ddNeg;
  }
  f.radius = std::max(f.spatialRadius, f.featureRadius);
  return f;
}

// out[x] = Σ_j k[j] in[x + j], in padded by the kernel's radius on both sides.
// Sixteen columns at a time are summed over every tap in a register and stored once (summing
// tap by tap over the whole row instead is bound by loading and storing the partial sums).
using F16 = float __attribute__((vector_size(64)));
inline F16 load16(const float* p) {
  F16 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline void convolve(const float* __restrict in, const std::vector<float>& k, int w, float* __restrict out) {
  const std::size_t taps = k.size();
  int x = 0;
  for (; x + 64 <= w; x += 64) {  // four independent sums hide the adds' latency
    F16 s0 = {}, s1 = {}, s2 = {}, s3 = {};
    for (std::size_t j = 0; j < taps; ++j) {
      const float* p = in + x + j;
      s0 += k[j] * load16(p), s1 += k[j] * load16(p + 16), s2 += k[j] * load16(p + 32), s3 += k[j] * load16(p + 48);
    }
    std::memcpy(out + x, &s0, sizeof s0), std::memcpy(out + x + 16, &s1, sizeof s1);
    std::memcpy(out + x + 32, &s2, sizeof s2), std::memcpy(out + x + 48, &s3, sizeof s3);
  }
  for (; x + 16 <= w; x += 16) {
    F16 sum = {};
    for (std::size_t j = 0; j < taps; ++j) sum += k[j] * load16(in + x + j);
    std::memcpy(out + x, &sum, sizeof sum);
  }
  for (; x < w; ++x) {
    float sum = 0;
    for (std::size_t j = 0; j < taps; ++j) sum += k[j] * in[x + j];
    out[x] = sum;
  }
}

// A band's working memory, kept per thread and reused across bands and exposures (allocating
// and zeroing it per band cost more than the filtering).
struct BandBuffers {
  struct Image {
    std::vector<float> y, cx, cz1, cz2, d, dd, g;  // horizontal pass: [row][w]
    std::vector<float> fy, fcx, fcz1, fcz2, dx, ddx, dy, ddy;  // vertical pass of one row
    std::vector<float> l, a, b, edge, point;                   // per-pixel values of one row
  };
  std::array<Image, 2> image;
  std::vector<float> yPad, cxPad, czPad, grey;
  std::vector<const float*> rows;
  void size(std::size_t bandRows, int w, int radius) {
    for (Image& i : image) {
      for (auto* v : {&i.y, &i.cx, &i.cz1, &i.cz2, &i.d, &i.dd, &i.g}) v->resize(bandRows * w);
      for (auto* v : {&i.fy, &i.fcx, &i.fcz1, &i.fcz2, &i.dx, &i.ddx, &i.dy, &i.ddy, &i.l, &i.a, &i.b, &i.edge, &i.point})
        v->resize(std::size_t(w));
    }
    for (auto* v : {&yPad, &cxPad, &czPad, &grey}) v->resize(std::size_t(w + 2 * radius));
  }
};
using Buffers = tbb::enumerable_thread_specific<BandBuffers>;

// The horizontal pass of one image row: YyCxCz (padded by clamping to the edge), then the four
// CSF filters and the three feature filters on normalized luminance.
// Only the columns [x0, x0 + n) are filtered; inputs beyond the image are clamped to its edge.
template <class Input>
void horizontal(const std::array<const float*, 3>& rgb, const Input& input, int w, int x0, int n, int row,
                const Filters& f, BandBuffers& buffers, BandBuffers::Image& out, std::size_t offset) {
  const int R = f.radius;
  const std::size_t base = std::size_t(row) * w;
  float* yPad = buffers.yPad.data();
  float* cxPad = buffers.cxPad.data();
  float* czPad = buffers.czPad.data();
  float* grey = buffers.grey.data();
  const float* __restrict red = rgb[0] + base;
  const float* __restrict green = rgb[1] + base;
  const float* __restrict blue = rgb[2] + base;
  auto put = [&](int i, int p) {
    const float r = input(red[p]), g = input(green[p]), b = input(blue[p]);
    const float x = (kXyzFromRgb[0] * r + kXyzFromRgb[1] * g + kXyzFromRgb[2] * b) / kWhiteX;
    const float y = kXyzFromRgb[3] * r + kXyzFromRgb[4] * g + kXyzFromRgb[5] * b;
    const float z = (kXyzFromRgb[6] * r + kXyzFromRgb[7] * g + kXyzFromRgb[8] * b) / kWhiteZ;
    yPad[i] = 116.0f * y - 16.0f;
    cxPad[i] = 500.0f * (x - y);
    czPad[i] = 200.0f * (y - z);
    grey[i] = y;  // (Yy + 16) / 116: luminance normalized to [0, 1]
  };
  // Padded positions i read column x0 − R + i: clamped on the left, direct, clamped on the right.
  const int total = n + 2 * R, left = std::clamp(R - x0, 0, total), right = std::clamp(w - x0 + R, left, total);
  for (int i = 0; i < left; ++i) put(i, 0);
  for (int i = left; i < right; ++i) put(i, x0 - R + i);
  for (int i = right; i < total; ++i) put(i, w - 1);
  const int s = R - f.spatialRadius, t = R - f.featureRadius;
  convolve(yPad + s, f.y, n, out.y.data() + offset);
  convolve(cxPad + s, f.cx, n, out.cx.data() + offset);
  convolve(czPad + s, f.cz1, n, out.cz1.data() + offset);
  convolve(czPad + s, f.cz2, n, out.cz2.data() + offset);
  convolve(grey + t, f.dg, n, out.d.data() + offset);
  convolve(grey + t, f.ddg, n, out.dd.data() + offset);
  convolve(grey + t, f.g, n, out.g.data() + offset);
}

// out[x] = Σ_j k[j] rows[clamp(y + j − r)][x], rows held from image row `first`.
inline void vertical(const std::vector<float>& rows, const std::vector<float>& k, int y, int h, int first, int w,
                     std::vector<const float*>& src, std::vector<float>& out) {
  const int r = int(k.size() / 2);
  const std::size_t taps = k.size();
  src.resize(taps);  // the kernel's rows
  for (std::size_t j = 0; j < taps; ++j)
    src[j] = rows.data() + std::size_t(std::clamp(y + int(j) - r, 0, h - 1) - first) * w;
  float* __restrict o = out.data();
  int x = 0;
  for (; x + 64 <= w; x += 64) {  // four independent sums hide the adds' latency
    F16 s0 = {}, s1 = {}, s2 = {}, s3 = {};
    for (std::size_t j = 0; j < taps; ++j) {
      const float* p = src[j] + x;
      s0 += k[j] * load16(p), s1 += k[j] * load16(p + 16), s2 += k[j] * load16(p + 32), s3 += k[j] * load16(p + 48);
    }
    std::memcpy(o + x, &s0, sizeof s0), std::memcpy(o + x + 16, &s1, sizeof s1);
    std::memcpy(o + x + 32, &s2, sizeof s2), std::memcpy(o + x + 48, &s3, sizeof s3);
  }
  for (; x + 16 <= w; x += 16) {
    F16 sum = {};
    for (std::size_t j = 0; j < taps; ++j) sum += k[j] * load16(src[j] + x);
    std::memcpy(o + x, &sum, sizeof sum);
  }
  for (; x < w; ++x) {
    float sum = 0;
    for (std::size_t j = 0; j < taps; ++j) sum += k[j] * src[j][x];
    o[x] = sum;
  }
}

// The per-pixel stages of a row, each a loop over restrict-qualified rows so that it vectorizes.

// Filtered YyCxCz back to linear RGB, clamped to the displayable range, then to Hunt-adjusted L*a*b*.
void toLab(const float* __restrict fy, const float* __restrict fcx, const float* __restrict fcz1,
           const float* __restrict fcz2, float* __restrict l, float* __restrict a, float* __restrict b, int w) {
  for (int x = 0; x < w; ++x) {
    const float yy = (fy[x] + 16.0f) / 116.0f;
    const float xx = (yy + fcx[x] / 500.0f) * kWhiteX;
    const float zz = (yy - (fcz1[x] + fcz2[x]) / 200.0f) * kWhiteZ;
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
// y differs; each band evaluates only the columns within f.radius of a difference in its rows
// and their neighbours (for an object on a black background, most of the image is skipped).
template <class Input>
void ldrFlip(const std::array<std::array<const float*, 3>, 2>& rgb, const Input& input, int w, int h, const Filters& f,
             const std::vector<std::pair<int, int>>& differing, Buffers& buffers, bool keepMax, float* error) {
  // The colour difference's maximum: between pure green and pure blue (paper, section 4.1).
  const float cmax = std::pow(hyab(labHunt(0, 1, 0), labHunt(0, 0, 1)), kQc);
  const int bands = (h + kBand - 1) / kBand;
  tbb::parallel_for(0, bands, [&](int band) {
    const int y0 = band * kBand, y1 = std::min(h, y0 + kBand);
    const int first = std::max(0, y0 - f.radius), last = std::min(h, y1 + f.radius);
    int lo = w, hi = 0;
    for (int y = first; y < last; ++y) lo = std::min(lo, differing[std::size_t(y)].first), hi = std::max(hi, differing[std::size_t(y)].second);
    const int x0 = std::max(0, lo - f.radius), x1 = std::min(w, hi + f.radius);
    if (!keepMax)
      for (int y = y0; y < y1; ++y) {
        float* row = error + std::size_t(y) * w;
        std::fill(row, row + x0, 0.0f);
        std::fill(row + std::max(x0, x1), row + w, 0.0f);
      }
    if (x1 <= x0) return;  // the band's pixels agree in both images
    const int n = x1 - x0;
    BandBuffers& buf = buffers.local();
    buf.size(std::size_t(last - first), w, f.radius);
    for (int i = 0; i < 2; ++i)
      for (int row = first; row < last; ++row)
        horizontal(rgb[i], input, w, x0, n, row, f, buf, buf.image[i], std::size_t(row - first) * n);
    for (int y = y0; y < y1; ++y) {
      for (BandBuffers::Image& im : buf.image) {
        vertical(im.y, f.y, y, h, first, n, buf.rows, im.fy);
        vertical(im.cx, f.cx, y, h, first, n, buf.rows, im.fcx);
        vertical(im.cz1, f.cz1, y, h, first, n, buf.rows, im.fcz1);
        vertical(im.cz2, f.cz2, y, h, first, n, buf.rows, im.fcz2);
        vertical(im.d, f.g, y, h, first, n, buf.rows, im.dx);
        vertical(im.dd, f.g, y, h, first, n, buf.rows, im.ddx);
        vertical(im.g, f.dg, y, h, first, n, buf.rows, im.dy);
        vertical(im.g, f.ddg, y, h, first, n, buf.rows, im.ddy);
        toLab(im.fy.data(), im.fcx.data(), im.fcz1.data(), im.fcz2.data(), im.l.data(), im.a.data(), im.b.data(), n);
        magnitudes(im.dx.data(), im.dy.data(), im.edge.data(), n);
        magnitudes(im.ddx.data(), im.ddy.data(), im.point.data(), n);
      }
      const BandBuffers::Image& p = buf.image[0];
      const BandBuffers::Image& q = buf.image[1];
      combine({p.l.data(), p.a.data(), p.b.data(), p.edge.data(), p.point.data()},
              {q.l.data(), q.a.data(), q.b.data(), q.edge.data(), q.point.data()}, cmax, keepMax, n,
              error + std::size_t(y) * w + x0);
    }
  });
}

// Narkowicz's fit of the ACES filmic curve, with HDR-FLIP's 0.6 pre-exposure folded in:
// (a x² + b x) / (c x² + d x + e).
constexpr float kAcesA = 0.6f * 0.6f * 2.51f, kAcesB = 0.6f * 0.03f;
constexpr float kAcesC = 0.6f * 0.6f * 2.43f, kAcesD = 0.6f * 0.59f, kAcesE = 0.14f;
inline float aces(float x) { return (x * x * kAcesA + x * kAcesB) / (x * x * kAcesC + x * kAcesD + kAcesE); }

// The automatic exposure range of HDR-FLIP (Eurographics 2021, section 5): from the exposure
// that maps the reference's brightest luminance to the tone curve's 0.85 up to the one that maps
// its median there.
void automaticExposures(const ImagePair& pair, FlipResult& result) {
  // x with aces(x) = 0.85: the larger root of (a − t c) x² + (b − t d) x − t e = 0.
  const double t = 0.85, qa = kAcesA - t * kAcesC, qb = kAcesB - t * kAcesD, qc = -t * kAcesE;
  const double xMax = (-qb + std::sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);  // qa > 0
  const float* lum = pair.plane(false, Channel::Y);
  const float* lumTest = pair.plane(true, Channel::Y);
  std::vector<float> values;
  auto gather = [&](const float* plane, auto keep) {
    values.clear();
    for (std::size_t p = 0; p < pair.pixels(); ++p)
      if (std::isfinite(plane[p]) && keep(p, plane[p])) values.push_back(plane[p]);
  };
  auto median = [&] {
    auto mid = values.begin() + std::ptrdiff_t(values.size() / 2);  // the upper median, as FLIP's tool
    std::nth_element(values.begin(), mid, values.end());
    return double(*mid);
  };
  gather(lum, [&](std::size_t p, float) { return pair.referenceCovers(p); });
  result.exposureSource = pair.coverage(false) ? "reference's covered pixels (A > 0)" : "all reference pixels";
  if (values.empty() || median() <= 0) {
    gather(lum, [](std::size_t, float v) { return v > 0; });
    result.exposureSource = "reference pixels of non-zero luminance";
  }
  if (values.empty()) {
    gather(lumTest, [](std::size_t, float v) { return v > 0; });
    result.exposureSource = "test pixels of non-zero luminance (the reference is black)";
  }
  if (values.empty()) {
    result.startExposure = result.stopExposure = 0;
    result.exposureSource = "none (both images are black)";
    return;
  }
  const double med = median();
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
  result.error.resize(pair.pixels());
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
    ldrFlip(rgb, [&](float v) { return std::clamp(finite(v), 0.0f, 1.0f); }, w, h, filters, differing, buffers, false,
            result.error.data());
  } else {
    if (options.exposures) {
      result.startExposure = options.exposures->first, result.stopExposure = options.exposures->second;
      result.exposureSource = "explicit";
    } else {
      automaticExposures(pair, result);
    }
    result.exposureCount = options.exposureCount > 0
                               ? options.exposureCount
                               : std::max(2, int(std::ceil(result.stopExposure - result.startExposure)));
    for (int k = 0; k < result.exposureCount; ++k) {
      const double e = result.startExposure +
                       k * (result.stopExposure - result.startExposure) / std::max(1, result.exposureCount - 1);
      const float scale = float(std::exp2(e));
      ldrFlip(rgb, [&](float v) { return std::clamp(aces(std::max(0.0f, finite(v) * scale)), 0.0f, 1.0f); }, w, h,
              filters, differing, buffers, k > 0, result.error.data());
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
