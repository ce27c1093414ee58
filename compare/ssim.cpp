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
constexpr int kBand = 64;   // output rows per task (each task recomputes 10 rows of the horizontal pass)

using Window = std::array<double, 2 * kRadius + 1>;

Window window() {
  Window g;
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) sum += g[i + kRadius] = std::exp(-(i * i) / (2 * kSigma * kSigma));
  for (double& v : g) v /= sum;
  return g;
}

// Per thread, reused across bands: a ring of the horizontal pass's last 11 rows (means and second
// moments of both images), small enough to stay in cache, one row of SSIM values, and one input
// row's x, y, x², y² and xy in double (products of floats are exact in double, so forming them
// once per pixel instead of once per tap changes nothing).
constexpr int kTaps = 2 * kRadius + 1;
struct BandBuffers {
  std::array<std::vector<double>, 5> ring;  // [plane][slot * n + column]
  std::array<std::vector<double>, 5> sums;  // one output row of each plane's vertical sums
  std::array<std::vector<double>, 5> input;
  std::vector<double> ssim;
  void size(std::size_t n) {
    for (auto& v : ring) v.resize(kTaps * n);
    for (auto& v : sums) v.resize(n);
    for (auto& v : input) v.resize(n + kTaps - 1);
    ssim.resize(n);
  }
  double* slot(int plane, int row, std::size_t n) { return ring[std::size_t(plane)].data() + std::size_t(row % kTaps) * n; }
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

// The window's horizontal sums of x, y, x², y² and xy at each of n output columns.
void horizontal(BandBuffers& buf, const float* __restrict x, const float* __restrict y, const Window& g, int n,
                const std::array<double*, 5>& out) {
  double* __restrict in[5];
  for (int p = 0; p < 5; ++p) in[p] = buf.input[std::size_t(p)].data();
  for (int c = 0; c < n + kTaps - 1; ++c) {
    const double a = x[c], b = y[c];
    in[0][c] = a, in[1][c] = b, in[2][c] = a * a, in[3][c] = b * b, in[4][c] = a * b;
  }
  for (int p = 0; p < 5; ++p) {
    const double* __restrict v = in[p];
    double* __restrict o = out[std::size_t(p)];
    for (int c = 0; c < n; ++c) o[c] = weighted(g, [&](int k) { return v[c + k]; });
  }
}

// One plane's vertical sums over the ring's rows top .. top + 10, for columns [c0, c1) of n (one
// plane at a time keeps the eleven row pointers in registers).
void vertical(BandBuffers& buf, int plane, int top, int n, int c0, int c1, const Window& g, double* __restrict out) {
  std::array<const double*, kTaps> rows;
  for (int k = 0; k < kTaps; ++k) rows[std::size_t(k)] = buf.slot(plane, top + k, std::size_t(n));
  for (int c = c0; c < c1; ++c) out[c] = weighted(g, [&](int k) { return rows[std::size_t(k)][c]; });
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
  tbb::enumerable_thread_specific<BandBuffers> buffers;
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
    BandBuffers& buf = buffers.local();
    const std::size_t n = std::size_t(ow);
    buf.size(n);
    std::fill(buf.ssim.begin(), buf.ssim.end(), 1.0);
    auto addRow = [&](int r) {  // the horizontal pass of input row r into its ring slot
      if (c1 <= c0) return;
      const std::size_t in = std::size_t(r) * w + c0;
      horizontal(buf, x + in, y + in, g, c1 - c0,
                 {buf.slot(0, r, n) + c0, buf.slot(1, r, n) + c0, buf.slot(2, r, n) + c0, buf.slot(3, r, n) + c0,
                  buf.slot(4, r, n) + c0});
    };
    for (int r = first; r < first + kTaps - 1; ++r) addRow(r);
    Sums& sums = bands[index];
    for (int r = first; r < last; ++r) {
      addRow(r + kTaps - 1);
      if (c1 > c0) {
        for (int p = 0; p < 5; ++p) vertical(buf, p, r, ow, c0, c1, g, buf.sums[std::size_t(p)].data());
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
