// SSIM against a direct evaluation written here: every 11×11 window summed in long double.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compare/ssim.hpp"

namespace valo::compare {
namespace {

ComparedImage grey(int w, int h, const std::vector<float>& v) {
  scene::Image img(w, h, {"R", "G", "B"});
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int c = 0; c < 3; ++c) img.pixels()[i * 3 + c] = v[i];
  return {img, Encoding::Linear, "generated"};
}

// Wang et al. 2004, eq. 13, with the Gaussian window of their reference implementation.
double directMeanSsim(const std::vector<float>& a, const std::vector<float>& b, int w, int h) {
  long double g[11], gs = 0;
  for (int i = -5; i <= 5; ++i) gs += g[i + 5] = std::exp(-(i * i) / (2 * 1.5L * 1.5L));
  long double total = 0;
  int count = 0;
  for (int y = 5; y < h - 5; ++y)
    for (int x = 5; x < w - 5; ++x) {
      long double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
      for (int j = -5; j <= 5; ++j)
        for (int i = -5; i <= 5; ++i) {
          const long double wgt = g[i + 5] * g[j + 5] / (gs * gs);
          const long double p = a[std::size_t(y + j) * w + x + i], q = b[std::size_t(y + j) * w + x + i];
          mx += wgt * p, my += wgt * q, xx += wgt * p * p, yy += wgt * q * q, xy += wgt * p * q;
        }
      const long double c1 = 0.01L * 0.01L, c2 = 0.03L * 0.03L;
      const long double vx = xx - mx * mx, vy = yy - my * my, cov = xy - mx * my;
      total += ((2 * mx * my + c1) * (2 * cov + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
      ++count;
    }
  return double(total / count);
}

TEST(Ssim, EqualsADirectEvaluationOfEveryWindow) {
  const int w = 61, h = 47;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> a(std::size_t(w) * h), b(a.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      a[p] = 0.5f + 0.4f * std::sin(0.3f * float(x)) * std::cos(0.2f * float(y));
      b[p] = a[p] + 0.05f * (u(rng) - 0.5f);
    }
  // The image's luminance is the grey value itself (0.2126 + 0.7152 + 0.0722 = 1).
  const ImagePair pair(grey(w, h, a), grey(w, h, b));
  std::vector<float> ya(pair.plane(false, Channel::Y), pair.plane(false, Channel::Y) + pair.pixels());
  std::vector<float> yb(pair.plane(true, Channel::Y), pair.plane(true, Channel::Y) + pair.pixels());
  const auto ssim = meanSsim(pair);
  EXPECT_NEAR(ssim[int(Mask::All)].mean, directMeanSsim(ya, yb, w, h), 1e-6);
  EXPECT_EQ(ssim[int(Mask::All)].pixels, std::size_t(w - 10) * (h - 10));
}

TEST(Ssim, ImagesDifferingInOneRegionEqualTheDirectEvaluation) {
  // Most windows are equal in both images: valo evaluates only those near the difference.
  const int w = 90, h = 150;
  std::vector<float> a(std::size_t(w) * h), b;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) a[std::size_t(y) * w + x] = 0.3f + 0.2f * std::sin(0.17f * float(x + 2 * y));
  b = a;
  for (int y = 70; y < 76; ++y)
    for (int x = 40; x < 44; ++x) b[std::size_t(y) * w + x] += 0.1f;
  const ImagePair pair(grey(w, h, a), grey(w, h, b));
  std::vector<float> ya(pair.plane(false, Channel::Y), pair.plane(false, Channel::Y) + pair.pixels());
  std::vector<float> yb(pair.plane(true, Channel::Y), pair.plane(true, Channel::Y) + pair.pixels());
  EXPECT_NEAR(meanSsim(pair)[int(Mask::All)].mean, directMeanSsim(ya, yb, w, h), 1e-6);
}

TEST(Ssim, IdenticalImagesGiveOne) {
  const int w = 40, h = 30;
  std::vector<float> a(std::size_t(w) * h);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = float(i % 17) / 17.0f;
  const ImagePair pair(grey(w, h, a), grey(w, h, a));
  EXPECT_DOUBLE_EQ(meanSsim(pair)[int(Mask::All)].mean, 1.0);
}

TEST(Ssim, TooSmallForAWindowIsNaN) {
  const ImagePair pair(grey(8, 8, std::vector<float>(64, 0.5f)), grey(8, 8, std::vector<float>(64, 0.5f)));
  EXPECT_TRUE(std::isnan(meanSsim(pair)[int(Mask::All)].mean));
}

}  // namespace
}  // namespace valo::compare
