#include "compare/flip.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>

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

constexpr int kBand = 32;  // output rows per task; the horizontal results of a band stay in cache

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
  float y = std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) / 3u + 709921077u);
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
  return t > d * d * d ? cubeRoot(t) : t / (3.0f * d * d) + 4.0f / 29.0f;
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
inline void convolve(const float* in, const std::vector<float>& k, int w, float* out) {
  std::fill(out, out + w, 0.0f);
  for (std::size_t j = 0; j < k.size(); ++j) {
    const float kj = k[j];
    const float* src = in + j;
    for (int x = 0; x < w; ++x) out[x] += kj * src[x];
  }
}

// The horizontal pass of one image row: YyCxCz (kept padded by clamping to the edge), then the
// four CSF filters and the three feature filters on normalized luminance.
struct HorizontalRows {
  std::vector<float> y, cx, cz1, cz2, d, dd, g;  // [row][w]
};

void horizontal(const std::array<const float*, 3>& rgb, int w, int row, const Filters& f, std::vector<float>& yPad,
                std::vector<float>& cxPad, std::vector<float>& czPad, std::vector<float>& grey, HorizontalRows& out,
                std::size_t offset) {
  const int R = f.radius;
  const std::size_t base = std::size_t(row) * w;
  for (int i = 0; i < w + 2 * R; ++i) {
    const std::size_t p = base + std::size_t(std::clamp(i - R, 0, w - 1));
    const float r = rgb[0][p], g = rgb[1][p], b = rgb[2][p];
    const float x = (kXyzFromRgb[0] * r + kXyzFromRgb[1] * g + kXyzFromRgb[2] * b) / kWhiteX;
    const float y = kXyzFromRgb[3] * r + kXyzFromRgb[4] * g + kXyzFromRgb[5] * b;
    const float z = (kXyzFromRgb[6] * r + kXyzFromRgb[7] * g + kXyzFromRgb[8] * b) / kWhiteZ;
    yPad[i] = 116.0f * y - 16.0f;
    cxPad[i] = 500.0f * (x - y);
    czPad[i] = 200.0f * (y - z);
    grey[i] = y;  // (Yy + 16) / 116: luminance normalized to [0, 1]
  }
  const int s = R - f.spatialRadius, t = R - f.featureRadius;
  convolve(yPad.data() + s, f.y, w, out.y.data() + offset);
  convolve(cxPad.data() + s, f.cx, w, out.cx.data() + offset);
  convolve(czPad.data() + s, f.cz1, w, out.cz1.data() + offset);
  convolve(czPad.data() + s, f.cz2, w, out.cz2.data() + offset);
  convolve(grey.data() + t, f.dg, w, out.d.data() + offset);
  convolve(grey.data() + t, f.ddg, w, out.dd.data() + offset);
  convolve(grey.data() + t, f.g, w, out.g.data() + offset);
}

// out[x] = Σ_j k[j] rows[clamp(y + j − r)][x], rows held from image row `first`.
inline void vertical(const std::vector<float>& rows, const std::vector<float>& k, int y, int h, int first, int w,
                     float* out) {
  const int r = int(k.size() / 2);
  std::fill(out, out + w, 0.0f);
  for (std::size_t j = 0; j < k.size(); ++j) {
    const float kj = k[j];
    const float* src = rows.data() + std::size_t(std::clamp(y + int(j) - r, 0, h - 1) - first) * w;
    for (int x = 0; x < w; ++x) out[x] += kj * src[x];
  }
}

// LDR-FLIP of two linear RGB images with values in [0, 1].
void ldrFlip(const std::array<std::array<const float*, 3>, 2>& rgb, int w, int h, const Filters& f, float* error) {
  // The colour difference's maximum: between pure green and pure blue (paper, section 4.1).
  const float cmax = std::pow(hyab(labHunt(0, 1, 0), labHunt(0, 0, 1)), kQc);
  const float pccmax = kPc * cmax;
  const int bands = (h + kBand - 1) / kBand;
  tbb::parallel_for(0, bands, [&](int band) {
    const int y0 = band * kBand, y1 = std::min(h, y0 + kBand);
    const int first = std::max(0, y0 - f.radius), last = std::min(h, y1 + f.radius);
    const std::size_t rows = std::size_t(last - first);
    std::array<HorizontalRows, 2> hr;
    std::vector<float> yPad(w + 2 * f.radius), cxPad(yPad.size()), czPad(yPad.size()), grey(yPad.size());
    for (int i = 0; i < 2; ++i) {
      for (auto* v : {&hr[i].y, &hr[i].cx, &hr[i].cz1, &hr[i].cz2, &hr[i].d, &hr[i].dd, &hr[i].g})
        v->resize(rows * w);
      for (int row = first; row < last; ++row)
        horizontal(rgb[i], w, row, f, yPad, cxPad, czPad, grey, hr[i], std::size_t(row - first) * w);
    }
    std::array<std::vector<float>, 2> fy, fcx, fcz, fcz2, dx, ddx, dy, ddy;
    for (int i = 0; i < 2; ++i)
      for (auto* v : {&fy[i], &fcx[i], &fcz[i], &fcz2[i], &dx[i], &ddx[i], &dy[i], &ddy[i]}) v->resize(w);
    for (int y = y0; y < y1; ++y) {
      for (int i = 0; i < 2; ++i) {
        vertical(hr[i].y, f.y, y, h, first, w, fy[i].data());
        vertical(hr[i].cx, f.cx, y, h, first, w, fcx[i].data());
        vertical(hr[i].cz1, f.cz1, y, h, first, w, fcz[i].data());
        vertical(hr[i].cz2, f.cz2, y, h, first, w, fcz2[i].data());
        vertical(hr[i].d, f.g, y, h, first, w, dx[i].data());
        vertical(hr[i].dd, f.g, y, h, first, w, ddx[i].data());
        vertical(hr[i].g, f.dg, y, h, first, w, dy[i].data());
        vertical(hr[i].g, f.ddg, y, h, first, w, ddy[i].data());
      }
      float* out = error + std::size_t(y) * w;
      for (int x = 0; x < w; ++x) {
        LabHunt lab[2];
        float edge[2], point[2];
        for (int i = 0; i < 2; ++i) {
          // Filtered YyCxCz back to linear RGB, clamped to the displayable range, then to L*a*b*.
          const float yy = (fy[i][x] + 16.0f) / 116.0f;
          const float xx = (yy + fcx[i][x] / 500.0f) * kWhiteX;
          const float zz = (yy - (fcz[i][x] + fcz2[i][x]) / 200.0f) * kWhiteZ;
          const float r = std::clamp(kRgbFromXyz[0] * xx + kRgbFromXyz[1] * yy + kRgbFromXyz[2] * zz, 0.0f, 1.0f);
          const float g = std::clamp(kRgbFromXyz[3] * xx + kRgbFromXyz[4] * yy + kRgbFromXyz[5] * zz, 0.0f, 1.0f);
          const float b = std::clamp(kRgbFromXyz[6] * xx + kRgbFromXyz[7] * yy + kRgbFromXyz[8] * zz, 0.0f, 1.0f);
          lab[i] = labHunt(r, g, b);
          edge[i] = std::sqrt(dx[i][x] * dx[i][x] + dy[i][x] * dy[i][x]);
          point[i] = std::sqrt(ddx[i][x] * ddx[i][x] + ddy[i][x] * ddy[i][x]);
        }
        // Colour difference, compressed and remapped so that p_c · cmax maps to p_t.
        float c = powPositive(hyab(lab[0], lab[1]), kQc);
        c = c < pccmax ? c * (kPt / pccmax) : kPt + (c - pccmax) / (cmax - pccmax) * (1.0f - kPt);
        const float feature =
            std::sqrt(std::max(std::fabs(edge[0] - edge[1]), std::fabs(point[0] - point[1])) / std::sqrt(2.0f));
        out[x] = powPositive(std::min(c, 1.0f), 1.0f - std::min(feature, 1.0f));
      }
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
  result.error.assign(pair.pixels(), 0.0f);
  const Filters filters = makeFilters(float(options.pixelsPerDegree));
  std::array<std::array<std::vector<float>, 3>, 2> planes;
  for (auto& image : planes)
    for (auto& plane : image) plane.resize(pair.pixels());
  std::array<std::array<const float*, 3>, 2> rgb;
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 3; ++c) rgb[i][c] = planes[i][c].data();
  // Inputs with NaN or Inf have no defined FLIP: those pixels are NaN in the error map.
  auto prepare = [&](float scale, bool toneMap) {
    tbb::parallel_for(std::size_t(0), pair.pixels(), std::size_t(1 << 14), [&](std::size_t begin) {
      const std::size_t end = std::min(pair.pixels(), begin + (1 << 14));
      for (int i = 0; i < 2; ++i)
        for (int c = 0; c < 3; ++c) {
          const float* src = pair.plane(i == 1, Channel(c));
          float* dst = planes[i][c].data();
          for (std::size_t p = begin; p < end; ++p) {
            const float v = toneMap ? aces(std::max(0.0f, src[p] * scale)) : src[p];
            dst[p] = std::clamp(std::isfinite(v) ? v : 0.0f, 0.0f, 1.0f);
          }
        }
    });
  };
  if (!result.hdr) {
    prepare(1.0f, false);
    ldrFlip(rgb, w, h, filters, result.error.data());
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
    std::vector<float> exposure(pair.pixels());
    for (int k = 0; k < result.exposureCount; ++k) {
      const double e = result.startExposure +
                       k * (result.stopExposure - result.startExposure) / std::max(1, result.exposureCount - 1);
      prepare(float(std::exp2(e)), true);
      ldrFlip(rgb, w, h, filters, exposure.data());
      for (std::size_t p = 0; p < pair.pixels(); ++p) result.error[p] = std::max(result.error[p], exposure[p]);
    }
  }
  for (int i = 0; i < 2; ++i)
    for (int c = 0; c < 3; ++c) {
      const float* src = pair.plane(i == 1, Channel(c));
      for (std::size_t p = 0; p < pair.pixels(); ++p)
        if (!std::isfinite(src[p])) result.error[p] = std::numeric_limits<float>::quiet_NaN();
    }
  return result;
}

}  // namespace valo::compare
