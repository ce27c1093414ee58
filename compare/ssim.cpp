#include "compare/ssim.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "compare/vec8.hpp"
#include "scene/lanes.hpp"

namespace valo::compare {
namespace {

constexpr int kRadius = 5;  // 11 taps
constexpr double kSigma = 1.5;
constexpr double kC1 = (0.01 * 1.0) * (0.01 * 1.0);
constexpr double kC2 = (0.03 * 1.0) * (0.03 * 1.0);
constexpr int kBand = 64;  // output rows per task

using scene::fmaLanes;  // a fused multiply-add per lane, or for one value
using Window = std::array<double, 2 * kRadius + 1>;

Window window() {
  Window g;
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) sum += g[i + kRadius] = std::exp(-(i * i) / (2 * kSigma * kSigma));
  for (double& v : g) v /= sum;
  return g;
}

// Per thread, reused across rows: one output row's vertical window sums of x, y, x², y² and xy
// at every input column, then its SSIM at every output column. Vertical first: the eleven input
// rows are read as floats (and their products formed in double, where they are exact), so each
// output row reads 88 bytes per pixel from cache, and the horizontal pass runs on rows that stay
// in L2 (a ring of eleven rows of five horizontal sums in double was 840 KB).
constexpr int kTaps = 2 * kRadius + 1;
struct RowBuffers {
  std::array<std::vector<double>, 5> vertical;  // [plane][input column]
  std::vector<double> ssim;                     // [output column]
  void size(std::size_t n) {
    for (auto& v : vertical) v.resize(n + kTaps - 1);
    ssim.resize(n);
  }
};

// The window is symmetric: tap k and tap 10 - k share a weight, so each pair is added before it
// is weighted (six products per output instead of eleven), and each weighting is fused with its
// sum (fmaLanes). `at(k)` is tap k's value; w[k] is tap k's weight in every lane of V (Halves).
template <class V, class At>
V weighted(const std::array<V, kRadius + 1>& w, At at) {
  V sum = w[kRadius] * at(kRadius);
#pragma GCC unroll 5
  for (int k = 0; k < kRadius; ++k) sum = fmaLanes(w[std::size_t(k)], at(k) + at(kTaps - 1 - k), sum);
  return sum;
}

// weighted() for two groups of columns at once, the second's taps `shift` to the right of the
// first's, step by step together, so that most taps both windows hold are loaded once and used
// by both while still in a register (summing one group after the other, GCC 12 loads them again
// rather than keep them).
template <class V, class At>
std::array<V, 2> weightedPair(const std::array<V, kRadius + 1>& w, int shift, At at) {
  std::array<V, 2> sum = {w[kRadius] * at(kRadius), w[kRadius] * at(shift + kRadius)};
#pragma GCC unroll 5
  for (int k = 0; k < kRadius; ++k) {
    const V wk = w[std::size_t(k)];
    sum[0] = fmaLanes(wk, at(k) + at(kTaps - 1 - k), sum[0]);
    sum[1] = fmaLanes(wk, at(shift + k) + at(shift + kTaps - 1 - k), sum[1]);
  }
  return sum;
}

// The columns summed at once, Columns: one register of doubles for the level the loops run at,
// D4 or D8 (scene/isa.hpp, registerBytes); each column's operations are the same at either
// width, so the result is too.
template <class Columns>
constexpr int kColumns = int(sizeof(Columns) / sizeof(double));
template <class Columns>
Columns widenColumns(const float* p) {
  if constexpr (sizeof(Columns) == 64) {
#if defined(__AVX512F__)
    return widen(load8(p));
#else
    return __builtin_convertvector(load8(p), Columns);
#endif
  } else {
#if defined(__AVX__)
    // One vcvtps2pd from memory: GCC 12 lowers the conversion below to two two-lane ones and an
    // insert, through the stack.
    return Columns(_mm256_cvtps_pd(_mm_loadu_ps(p)));
#else
    float __attribute__((vector_size(16))) v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, Columns);
#endif
  }
}

// The window's taps 0 .. 5 (the rest mirror them) for one column (double) and for kColumns,
// broadcast once: GCC 12 builds a vector wider than the target's from a double through the
// stack, and a store-forwarding stall per weight per output in the loops was most of SSIM's
// time on AVX2.
template <class Columns>
struct Halves {
  std::array<double, kRadius + 1> one;
  std::array<Columns, kRadius + 1> columns;
  explicit Halves(const Window& g) {
    for (std::size_t k = 0; k <= kRadius; ++k) one[k] = g[k], columns[k] = g[k] - Columns{};
  }
};

// The vertical sums of x, y, x², y² and xy over input rows top .. top + 10 of a w-wide image, at
// input columns [c0, c1). kColumns columns at a time are summed over every row in registers and
// stored once (row by row, the five partial sums were loaded and stored eleven times over).
template <class Columns>
void vertical(RowBuffers& buf, const float* x, const float* y, int w, int top, int c0, int c1, const Window& g) {
  // The centre row, then the pairs of rows that share a weight, in weighted()'s order.
  std::array<const float*, kTaps> xr, yr;
  for (int k = 0; k < kTaps; ++k) xr[k] = x + std::size_t(top + k) * w, yr[k] = y + std::size_t(top + k) * w;
  // One column group's sums: V is double (one column) or Columns, load(p) reads V's columns at p.
  // x and y take the same operations in the same order, so equal images give equal sums (and
  // SSIM exactly 1, below).
  const auto sums = [&]<class V>(int c, auto load, const std::array<V, kRadius + 1>& weight) {
    const V a = load(xr[kRadius] + c), b = load(yr[kRadius] + c), gc = weight[kRadius];
    std::array<V, 5> s = {gc * a, gc * b, gc * (a * a), gc * (b * b), gc * (a * b)};
    for (int k = 0; k < kRadius; ++k) {
      const V a0 = load(xr[k] + c), a1 = load(xr[kTaps - 1 - k] + c);
      const V b0 = load(yr[k] + c), b1 = load(yr[kTaps - 1 - k] + c);
      const V gk = weight[std::size_t(k)];
      s[0] = fmaLanes(gk, a0 + a1, s[0]);
      s[1] = fmaLanes(gk, b0 + b1, s[1]);
      s[2] = fmaLanes(gk, fmaLanes(a1, a1, a0 * a0), s[2]);
      s[3] = fmaLanes(gk, fmaLanes(b1, b1, b0 * b0), s[3]);
      s[4] = fmaLanes(gk, fmaLanes(a1, b1, a0 * b0), s[4]);
    }
    return s;
  };
  const Halves<Columns> weight(g);
  int c = c0;
  for (; c + kColumns<Columns> <= c1; c += kColumns<Columns>) {
    const std::array<Columns, 5> s = sums(
        c, [](const float* p) { return widenColumns<Columns>(p); }, weight.columns);
    for (int p = 0; p < 5; ++p) storeLanes(buf.vertical[std::size_t(p)].data() + c, s[std::size_t(p)]);
  }
  for (; c < c1; ++c) {
    const std::array<double, 5> s = sums(
        c, [](const float* p) { return double(*p); }, weight.one);
    for (int p = 0; p < 5; ++p) buf.vertical[std::size_t(p)][std::size_t(c)] = s[std::size_t(p)];
  }
}

// SSIM at output columns [c0, c1) (output column c's window covers input columns c .. c + 10):
// the horizontal sums of the vertical ones, then eq. 13 from the window's means and second
// moments, kColumns columns at a time in registers. Two groups of kColumns are summed together
// (weightedPair), the second's window kColumns to the right: on AVX2, where the loads bounded
// the loop, eight columns take 15 to 18 loads of four doubles per plane instead of 22.
template <class Columns>
void horizontalSsim(RowBuffers& buf, int c0, int c1, const Window& window) {
  const Halves<Columns> g(window);  // a local copy: the stores below cannot change it
  std::array<const double*, 5> v;
  for (int p = 0; p < 5; ++p) v[std::size_t(p)] = buf.vertical[std::size_t(p)].data();
  double* __restrict out = buf.ssim.data();
  // Eq. 13 from the window sums m of x, y, x², y² and xy.
  const auto ssim = []<class V>(const std::array<V, 5>& m) {
    const V mx = m[0], my = m[1];
    const V vx = m[2] - mx * mx, vy = m[3] - my * my, cov = m[4] - mx * my;
    return ((2 * mx * my + kC1) * (2 * cov + kC2)) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
  };
  constexpr int n = kColumns<Columns>;
  const auto load = [](const double* p) { return loadLanes<Columns>(p); };
  int c = c0;
  for (; c + 2 * n <= c1; c += 2 * n) {
    std::array<Columns, 5> left, right;
    for (std::size_t p = 0; p < 5; ++p) {
      const double* at = v[p] + c;
      const std::array<Columns, 2> sums = weightedPair(g.columns, n, [&](int k) { return load(at + k); });
      left[p] = sums[0], right[p] = sums[1];
    }
    storeLanes(out + c, ssim(left));
    storeLanes(out + c + n, ssim(right));
  }
  for (; c + n <= c1; c += n) {
    std::array<Columns, 5> m;
    for (std::size_t p = 0; p < 5; ++p) m[p] = weighted(g.columns, [&](int k) { return load(v[p] + c + k); });
    storeLanes(out + c, ssim(m));
  }
  for (; c < c1; ++c) {
    std::array<double, 5> m;
    for (std::size_t p = 0; p < 5; ++p) m[p] = weighted(g.one, [&](int k) { return v[p][c + k]; });
    out[c] = ssim(m);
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
    // From each end, eight columns at a time while all eight are equal.
    int lo = 0, hi = w;
    while (lo + 8 <= w && laneMask(load8(a + lo) == load8(b + lo)) == 0xffu) lo += 8;
    while (lo < w && a[lo] == b[lo]) ++lo;
    while (hi - 8 >= lo && laneMask(load8(a + hi - 8) == load8(b + hi - 8)) == 0xffu) hi -= 8;
    while (hi > lo && a[hi - 1] == b[hi - 1]) --hi;
    differing[std::size_t(r)] = {lo, hi};
  });
  const auto band = [&]<class Columns>(std::size_t index) {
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
        vertical<Columns>(buf, x, y, w, r, c0, c1 + kTaps - 1, g);
        horizontalSsim<Columns>(buf, c0, c1, g);
      }
      const Mask* mask = masks + std::size_t(r + kRadius) * w + kRadius;
      forEachMaskRun(mask, ow, [&](int r0, int r1, Mask m) {
        sums.sum[int(m)] += sumRun(buf.ssim.data() + r0, r1 - r0);
        sums.count[int(m)] += std::size_t(r1 - r0);
      });
    }
  };
  parallelForInRegisters<D4, D8>(bands.size(), band);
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
