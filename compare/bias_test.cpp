#include "compare/bias_test.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene/error.hpp"

namespace valo::compare {
namespace {

// The continued fraction of the incomplete beta function by the modified Lentz method
// (Press et al., Numerical Recipes, 3rd ed., §6.4): converges for x < (a + 1) / (a + b + 2).
double betaFraction(double a, double b, double x) {
  constexpr double tiny = 1e-300, eps = 1e-15;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d, c = 1 + aa / c;
    if (std::fabs(d) < tiny) d = tiny;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d, h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d, c = 1 + aa / c;
    if (std::fabs(d) < tiny) d = tiny;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < eps) break;
  }
  return h;
}

// I_x(a, b).
double regularizedBeta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  return x < (a + 1) / (a + b + 2) ? front * betaFraction(a, b, x) / a : 1 - front * betaFraction(b, a, 1 - x) / b;
}

}  // namespace

double studentTwoSided(double t, double dof) {
  if (std::isnan(t)) return 0;
  if (std::isinf(t)) return 0;
  return regularizedBeta(dof / 2, 0.5, dof / (dof + t * t));
}

BiasStats biasTest(const ComparedImage& reference, const std::vector<ComparedImage>& frames, double alpha,
                   const std::vector<std::uint8_t>& leftOut) {
  if (frames.size() < 2) throw scene::InputError("the bias test needs at least 2 frames");
  const int w = reference.image.width(), h = reference.image.height();
  const std::size_t n = std::size_t(w) * h;
  const auto tested = [&](std::size_t p) { return leftOut.empty() || !leftOut[p]; };
  const std::size_t judged = leftOut.empty() ? n : std::size_t(std::count(leftOut.begin(), leftOut.end(), 0));
  // Per pixel and channel: the reference's value and the frames' running mean and sum of squared
  // deviations (Welford), in double.
  std::vector<double> ref(3 * n), mean(3 * n, 0.0), m2(3 * n, 0.0);
  std::vector<std::uint8_t> bad(n, 0);  // a non-finite value in the reference or a frame
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const ImagePair pair(reference, frames[k]);
    for (int c = 0; c < 3; ++c) {
      const float* r = pair.plane(false, Channel(c));
      const float* f = pair.plane(true, Channel(c));
      for (std::size_t p = 0; p < n; ++p) {
        const std::size_t i = std::size_t(c) * n + p;
        if (!std::isfinite(r[p]) || !std::isfinite(f[p])) bad[p] = 1;
        if (k == 0) ref[i] = r[p];
        const double delta = f[p] - mean[i];
        mean[i] += delta / double(k + 1);
        m2[i] += delta * (f[p] - mean[i]);
      }
    }
  }
  BiasStats s;
  s.frames = int(frames.size());
  s.alpha = alpha;
  s.tests = 3 * judged;
  s.threshold = -std::expm1(std::log1p(-alpha) / double(s.tests));
  const double dof = double(frames.size() - 1);
  for (std::size_t p = 0; p < n; ++p) {
    if (!tested(p)) continue;
    bool rejected = false;
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = std::size_t(c) * n + p;
      double pValue = 0;
      if (!bad[p]) {
        const double variance = m2[i] / dof, diff = mean[i] - ref[i];
        pValue = variance > 0 ? studentTwoSided(diff / std::sqrt(variance / double(frames.size())), dof)
                              : (diff == 0 ? 1.0 : 0.0);
      }
      if (pValue < s.minP) s.minP = pValue, s.minX = int(p % std::size_t(w)), s.minY = int(p / std::size_t(w));
      if (pValue < s.threshold) ++s.rejected, rejected = true;
    }
    s.pixels += rejected;
  }
  // No pixel tested is no evidence either way: NaN, which no gate passes.
  s.fraction = judged ? double(s.pixels) / double(judged) : std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace valo::compare
