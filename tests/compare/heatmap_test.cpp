// Heatmaps: their size, the colour bar's ends, and the signed map's sides.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "compare/heatmap.hpp"
#include "scene/image_draw.hpp"

namespace valo::compare {
namespace {

ImagePair ramp(int w, int h, float offset) {
  scene::Image a(w, h, {"R", "G", "B"}), b(w, h, {"R", "G", "B"});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) {
        a.at(x, y, c) = 0.5f;
        b.at(x, y, c) = 0.5f + offset * (float(x) / float(w - 1) - 0.5f);  // darker left, brighter right
      }
  return ImagePair({a, Encoding::Linear, "a"}, {b, Encoding::Linear, "b"});
}

void expectColour(const scene::Image& img, int x, int y, const scene::Rgb& c, const std::string& what) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(img.at(x, y, i), c[i], 1e-6) << what << " channel " << i;
}

TEST(Heatmap, HasTheImageSizePlusTheColourBarWhoseEndsAreTheColormapsEnds) {
  const ImagePair pair = ramp(160, 90, 0.2f);
  for (const char* map : {"magma", "viridis", "inferno"}) {
    HeatmapOptions o;
    o.colormap = map;
    const scene::Image heat = heatmap(pair, o);
    EXPECT_EQ(heat.width(), 160 + kColourBarWidth);
    EXPECT_EQ(heat.height(), 90);
    const std::vector<scene::Rgb> table = scene::colormap(map, 256);
    // The bar's top row is the map at 1, its bottom row the map at 0.
    const ColourBar bar = colourBarOf(160, 90);
    EXPECT_GE(bar.x0, 160);
    EXPECT_LE(bar.x1, heat.width());
    EXPECT_GT(bar.bottom - bar.top, 60);
    for (int x = bar.x0; x < bar.x1; ++x) {
      expectColour(heat, x, bar.top, table.back(), std::string(map) + " top");
      expectColour(heat, x, bar.bottom, table.front(), std::string(map) + " bottom");
    }
    // |Δ| is largest at the image's left and right edges: the map's top colour there.
    expectColour(heat, 0, 45, table.back(), std::string(map) + " largest error");
  }
}

TEST(Heatmap, SignedMapIsBlueWhereTheTestIsDarkerAndRedWhereBrighter) {
  const ImagePair pair = ramp(100, 20, 0.2f);
  const scene::Image s = signedMap(pair, {});
  EXPECT_EQ(s.width(), 100 + kColourBarWidth);
  EXPECT_GT(s.at(0, 10, 2), s.at(0, 10, 0)) << "darker: blue";
  EXPECT_GT(s.at(99, 10, 0), s.at(99, 10, 2)) << "brighter: red";
}

TEST(Heatmap, LogScaleAndNonFinitePixels) {
  const int w = 100, h = 40;
  ImagePair pair = ramp(w, h, 0.2f);
  HeatmapOptions o;
  o.scale = HeatScale::Log;
  const scene::Image heat = heatmap(pair, o);
  EXPECT_EQ(heat.width(), w + kColourBarWidth);
  // Every pixel's colour from the log law, evaluated here from the ramp's own values: the
  // fraction log10(|Δ| / bottom) / decades over [bottom, top] = [top · 10^−4, largest |Δ|], as
  // the colormap's nearest entry (one entry either way where rounding is a tie).
  const std::vector<scene::Rgb> table = scene::colormap(o.colormap, 256);
  std::vector<double> delta(w);
  for (int x = 0; x < w; ++x)
    delta[x] = std::fabs(double(pair.plane(true, Channel::R)[x]) - pair.plane(false, Channel::R)[x]);
  const double top = *std::max_element(delta.begin(), delta.end()), bottom = top * std::pow(10.0, -o.decades);
  int checked = 0;
  for (int x = 0; x < w; ++x) {
    const double f = delta[x] <= bottom ? 0.0 : std::min(1.0, std::log10(delta[x] / bottom) / o.decades);
    const int expected = int(std::lround(f * 255));
    bool matches = false;
    for (int k = std::max(0, expected - 1); k <= std::min(255, expected + 1); ++k) {
      bool same = true;
      for (int c = 0; c < 3; ++c)
        same = same && std::fabs(heat.at(x, h / 2, c) - table[std::size_t(k)][std::size_t(c)]) < 1e-6;
      matches = matches || same;
    }
    EXPECT_TRUE(matches) << "x " << x << ": |delta| " << delta[x] << ", expected entry " << expected;
    checked += f > 0.05 && f < 0.95;  // the law is exercised inside the range, not only at its ends
  }
  EXPECT_GT(checked, 10);
  scene::Image a(10, 10, {"R", "G", "B"}), b(10, 10, {"R", "G", "B"});
  b.at(3, 4, 0) = std::numeric_limits<float>::quiet_NaN();
  const scene::Image nan = heatmap(ImagePair({a, Encoding::Linear, "a"}, {b, Encoding::Linear, "b"}), {});
  expectColour(nan, 3, 4, {0, 1, 0}, "NaN");
}

TEST(Heatmap, StripPutsReferenceTestAndMapSideBySideUnderLabels) {
  const ImagePair pair = ramp(64, 32, 0.2f);
  const scene::Image heat = heatmap(pair, {});
  const scene::Image strip = compare::strip(pair, heat, "|error|");
  EXPECT_EQ(strip.width(), 2 * 64 + heat.width());
  EXPECT_GT(strip.height(), 32);
}

}  // namespace
}  // namespace valo::compare
