#include "compare/ssim.hpp"

#include <array>
#include <cmath>
#include <algorithm>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

constexpr int kRadius = 5;  // 11 taps
constexpr double kSigma = 1.5;
constexpr double kC1 = (0.01 * 1.0) * (0.01 * 1.0);
constexpr double kC2 = (0.03 * 1.0) * (0.03 * 1.0);
constexpr int kBand = 64;   // output rows per task

using Window = std::array<double, 2 * kRadius + 1>;

Window window() {
  Window g;
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) sum += g[i + kRadius] = std::exp(-(i * i) / (2 * kSigma * kSigma));
  for (double& v : g) v /= sum;
  return g;
}

// Per thread, reused across rows: one output row's vertical window sums of x, y, x², y² and xy
// at every input column, then their horizontal sums at every output column. Vertical first: the
// eleven input rows are read as floats (and their products formed in double, where they are
// exact), so each output row reads 88 bytes per pixel from cache, and the horizontal pass runs on
// rows that stay in L1 (a ring of eleven rows of five horizontal sums in double was 840 KB).
constexpr int kTaps = 2 * kRadius + 1;
struct RowBuffers {
  std::array<std::vector<double>, 5> vertical;  // [plane][input column]
  std::array<std::vector<double>, 5> sums;      // [plane][output column]
  std::vector<double> ssim;
  void size(std::size_t n) {
    for (auto& v : vertical) v.resize(n + kTaps - 1);
    for (auto& v : sums) v.resize(n);
    ssim.resize(n);
  }
};

// The window is symmetric: tap k and tap 10 - k share a weight, so each pair is added before it
// is weighted (six products per output instead of eleven). `at(k)` is tap k's value.
template <class At>
double weighted(const Window& g, At at) {
  double sum = g[kRadius] * at(kRadius);
#pragma GCC unroll 5
  for (int k = 0; k < kRadius; ++k) sum += g[k] * (at(k) + at(kTaps - 1 - k));
  return sum;
}

// The vertical sums of x, y, x², y² and xy over input rows top .. top + 10 of a w-wide image, at
// input columns [c0, c1).
void vertical(RowBuffers& buf, const float* x, const float* y, int w, int top, int c0, int c1, const Window& g) {
  double* __restrict sx = buf.vertical[0].data();
  double* __restrict sy = buf.vertical[1].data();
  double* __restrict sxx = buf.vertical[2].data();
  double* __restrict syy = buf.vertical[3].data();
  double* __restrict sxy = buf.vertical[4].data();
  // The centre row, then the pairs of rows that share a weight, in weighted()'s order.
  const float* __restrict xc = x + std::size_t(top + kRadius) * w;
  const float* __restrict yc = y + std::size_t(top + kRadius) * w;
  const double gc = g[kRadius];
  for (int c = c0; c < c1; ++c) {
    const double a = xc[c], b = yc[c];
    sx[c] = gc * a, sy[c] = gc * b, sxx[c] = gc * (a * a), syy[c] = gc * (b * b), sxy[c] = gc * (a * b);
  }
  for (int k = 0; k < kRadius; ++k) {
    const float* __restrict x0 = x + std::size_t(top + k) * w;
    const float* __restrict x1 = x + std::size_t(top + kTaps - 1 - k) * w;
    const float* __restrict y0 = y + std::size_t(top + k) * w;
    const float* __restrict y1 = y + std::size_t(top + kTaps - 1 - k) * w;
    const double gk = g[std::size_t(k)];
    for (int c = c0; c < c1; ++c) {
      const double a0 = x0[c], a1 = x1[c], b0 = y0[c], b1 = y1[c];
      sx[c] += gk * (a0 + a1);
      sy[c] += gk * (b0 + b1);
      sxx[c] += gk * (a0 * a0 + a1 * a1);
      syy[c] += gk * (b0 * b0 + b1 * b1);
      sxy[c] += gk * (a0 * b0 + a1 * b1);
    }
  }
}

// The horizontal sums of the vertical ones at output columns [c0, c1) (output column c's window
// covers input columns c .. c + 10).
void horizontal(RowBuffers& buf, int c0, int c1, const Window& window) {
  const Window g = window;  // a local copy: the stores below cannot change it, so the loop vectorizes
  for (int p = 0; p < 5; ++p) {
    const double* __restrict v = buf.vertical[std::size_t(p)].data();
    double* __restrict o = buf.sums[std::size_t(p)].data();
    for (int c = c0; c < c1; ++c) o[c] = weighted(g, [&](int k) { return v[c + k]; });
  }
}

// The SSIM of each window from its means and second moments (eq. 13).
void ssimRow(const double* __restrict mx, const double* __restrict my, const double* __restrict sxx,
             const double* __restrict syy, const double* __restrict sxy, int n, double* __restrict out) {
  for (int c = 0; c < n; ++c) {
    const double vx = sxx[c] - mx[c] * mx[c], vy = syy[c] - my[c] * my[c], cov = sxy[c] - mx[c] * my[c];
    out[c] = ((2 * mx[c] * my[c] + kC1) * (2 * cov + kC2)) / ((mx[c] * mx[c] + my[c] * my[c] + kC1) * (vx + vy + kC2));
  }
}

// Σ v[c] over a run, in four interleaved partial sums (a fixed order, and no add latency chain).
double sumRun(const double* v, int n) {
  double a = 0, b = 0, c = 0, d = 0;
  int i = 0;
  for (; i + 4 <= n; i += 4) a += v[i], b += v[i + 1], c += v[i + 2], d += v[i + 3];
  for (; i < n; ++i) a += v[i];
  return (a + b) + (c + d);
}

struct Sums {
  std::array<double, 4> sum{};
  std::array<std::size_t, 4> count{};
};

}  // namespace

std::array<SsimMean, 4> meanSsim(const ImagePair& pair) {
  const int w = pair.width(), h = pair.height();
  const int ow = w - 2 * kRadius, oh = h - 2 * kRadius;  // valid windows
  std::array<SsimMean, 4> result;
  for (SsimMean& r : result) r.mean = std::numeric_limits<double>::quiet_NaN();
  if (ow <= 0 || oh <= 0) return result;

  const auto g = window();
  const float* x = pair.plane(false, Channel::Y);
  const float* y = pair.plane(true, Channel::Y);
  const Mask* masks = pair.masks();
  // Sums per band, added in band order: the mean does not depend on the threads' split.
  std::vector<Sums> bands(std::size_t((oh + kBand - 1) / kBand));
  tbb::enumerable_thread_specific<RowBuffers> buffers;
  // Where each row's luminance differs between the images (NaN always differs). A window whose
  // values are equal in both has SSIM exactly 1 (numerator and denominator of eq. 13 are then
  // computed from equal terms), so only windows within reach of a difference are evaluated.
  std::vector<std::pair<int, int>> differing(static_cast<std::size_t>(h));
  tbb::parallel_for(0, h, [&](int r) {
    const float* a = x + std::size_t(r) * w;
    const float* b = y + std::size_t(r) * w;
    int lo = 0, hi = w;
    while (lo < w && a[lo] == b[lo]) ++lo;
    while (hi > lo && a[hi - 1] == b[hi - 1]) --hi;
    differing[std::size_t(r)] = {lo, hi};
  });
  tbb::parallel_for(std::size_t(0), bands.size(), [&](std::size_t index) {
    const int first = int(index) * kBand, last = std::min(oh, first + kBand);
    int lo = w, hi = 0;
    for (int r = first; r < last + kTaps - 1; ++r)
      lo = std::min(lo, differing[std::size_t(r)].first), hi = std::max(hi, differing[std::size_t(r)].second);
    // Output column c's window covers input columns c .. c + 10.
    const int c0 = std::max(0, lo - (kTaps - 1)), c1 = std::max(c0, std::min(ow, hi));
    RowBuffers& buf = buffers.local();
    buf.size(std::size_t(ow));
    std::fill(buf.ssim.begin(), buf.ssim.end(), 1.0);
    Sums& sums = bands[index];
    for (int r = first; r < last; ++r) {
      if (c1 > c0) {
        vertical(buf, x, y, w, r, c0, c1 + kTaps - 1, g);
        horizontal(buf, c0, c1, g);
        ssimRow(buf.sums[0].data() + c0, buf.sums[1].data() + c0, buf.sums[2].data() + c0, buf.sums[3].data() + c0,
                buf.sums[4].data() + c0, c1 - c0, buf.ssim.data() + c0);
      }
      const Mask* mask = masks + std::size_t(r + kRadius) * w + kRadius;
      forEachMaskRun(mask, ow, [&](int r0, int r1, Mask m) {
        sums.sum[int(m)] += sumRun(buf.ssim.data() + r0, r1 - r0);
        sums.count[int(m)] += std::size_t(r1 - r0);
      });
    }
  });
  Sums total;
  for (const Sums& s : bands)
    for (int m = 0; m < 3; ++m) total.sum[m] += s.sum[m], total.count[m] += s.count[m];
  for (int m = 0; m < 3; ++m) total.sum[int(Mask::All)] += total.sum[m], total.count[int(Mask::All)] += total.count[m];
  for (int m = 0; m < 4; ++m) {
    result[m].pixels = total.count[m];
    if (total.count[m] > 0) result[m].mean = total.sum[m] / double(total.count[m]);
  }
  return result;
}

}  // namespace valo::compare
