#include "compare/ssim.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace valo::compare {
namespace {

constexpr int kRadius = 5;  // 11 taps
constexpr double kSigma = 1.5;
constexpr double kC1 = (0.01 * 1.0) * (0.01 * 1.0);
constexpr double kC2 = (0.03 * 1.0) * (0.03 * 1.0);
constexpr int kBand = 32;   // output rows per task: the horizontal pass of a band stays in cache

std::array<double, 2 * kRadius + 1> window() {
  std::array<double, 2 * kRadius + 1> g;
  double sum = 0;
  for (int i = -kRadius; i <= kRadius; ++i) sum += g[i + kRadius] = std::exp(-(i * i) / (2 * kSigma * kSigma));
  for (double& v : g) v /= sum;
  return g;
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
  const std::vector<Mask>& masks = pair.masks();
  // Sums per band, added in band order: the mean does not depend on the threads' split.
  std::vector<Sums> bands(std::size_t((oh + kBand - 1) / kBand));
  tbb::parallel_for(std::size_t(0), bands.size(), [&](std::size_t index) {
    const tbb::blocked_range<int> band(int(index) * kBand, std::min(oh, int(index + 1) * kBand));
    // Horizontal pass over the band's input rows: means and second moments of both images.
    const int rows = int(band.size()) + 2 * kRadius;
    std::vector<double> hx(std::size_t(rows) * ow), hy(hx.size()), hxx(hx.size()), hyy(hx.size()), hxy(hx.size());
    for (int r = 0; r < rows; ++r) {
      const std::size_t in = std::size_t(band.begin() + r) * w;
      double* ox = &hx[std::size_t(r) * ow];
      double* oy = &hy[std::size_t(r) * ow];
      double* oxx = &hxx[std::size_t(r) * ow];
      double* oyy = &hyy[std::size_t(r) * ow];
      double* oxy = &hxy[std::size_t(r) * ow];
      for (int c = 0; c < ow; ++c) ox[c] = oy[c] = oxx[c] = oyy[c] = oxy[c] = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) {
        const double gk = g[k];
        const float* px = x + in + k;
        const float* py = y + in + k;
        for (int c = 0; c < ow; ++c) {
          const double a = px[c], b = py[c];
          ox[c] += gk * a;
          oy[c] += gk * b;
          oxx[c] += gk * (a * a);
          oyy[c] += gk * (b * b);
          oxy[c] += gk * (a * b);
        }
      }
    }
    // Vertical pass and the SSIM of each window.
    Sums& sums = bands[index];
    std::vector<double> mx(ow), my(ow), sxx(ow), syy(ow), sxy(ow);
    for (int r = band.begin(); r < band.end(); ++r) {
      const int r0 = r - band.begin();
      for (int c = 0; c < ow; ++c) mx[c] = my[c] = sxx[c] = syy[c] = sxy[c] = 0;
      for (int k = 0; k <= 2 * kRadius; ++k) {
        const double gk = g[k];
        const std::size_t row = std::size_t(r0 + k) * ow;
        for (int c = 0; c < ow; ++c) {
          mx[c] += gk * hx[row + c];
          my[c] += gk * hy[row + c];
          sxx[c] += gk * hxx[row + c];
          syy[c] += gk * hyy[row + c];
          sxy[c] += gk * hxy[row + c];
        }
      }
      const std::size_t maskRow = std::size_t(r + kRadius) * w + kRadius;
      for (int c = 0; c < ow; ++c) {
        const double vx = sxx[c] - mx[c] * mx[c], vy = syy[c] - my[c] * my[c], cov = sxy[c] - mx[c] * my[c];
        const double s = ((2 * mx[c] * my[c] + kC1) * (2 * cov + kC2)) /
                         ((mx[c] * mx[c] + my[c] * my[c] + kC1) * (vx + vy + kC2));
        const int m = int(masks[maskRow + c]);
        sums.sum[m] += s;
        ++sums.count[m];
      }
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
