#include "compare/heatmap.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "scene/image_draw.hpp"
#include "scene/image_io.hpp"
#include "scene/isa.hpp"

namespace valo::compare {
namespace {

constexpr scene::Rgb kNonFinite = {0.0f, 1.0f, 0.0f};
constexpr scene::Rgb kText = {0.92f, 0.92f, 0.92f};
constexpr scene::Rgb kPanel = {0.12f, 0.12f, 0.12f};
constexpr int kTextSize = 12;
constexpr int kLabelBand = 22;

// Moreland's cool-warm diverging map ("Diverging Color Maps for Scientific Visualization", 2009):
// its blue end, neutral midpoint and red end, interpolated linearly in display space.
constexpr std::array<scene::Rgb, 3> kDiverging = {
    {{0.230f, 0.299f, 0.754f}, {0.865f, 0.865f, 0.865f}, {0.706f, 0.016f, 0.150f}}};

scene::Rgb diverging(float f) {  // f in [0, 1]
  const float s = std::clamp(f, 0.0f, 1.0f) * 2.0f;
  const int k = s < 1.0f ? 0 : 1;
  const float t = s - float(k);
  return {kDiverging[k][0] + t * (kDiverging[k + 1][0] - kDiverging[k][0]),
          kDiverging[k][1] + t * (kDiverging[k + 1][1] - kDiverging[k][1]),
          kDiverging[k][2] + t * (kDiverging[k + 1][2] - kDiverging[k][2])};
}

void put(scene::Image& image, int x, int y, const scene::Rgb& c) {
  for (int i = 0; i < 3; ++i) image.at(x, y, i) = c[std::size_t(i)];
}

void fill(scene::Image& image, const scene::Rgb& c) {
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x) put(image, x, y, c);
}

// A map's image: w × h for the map (every pixel of which the caller writes), then the colour
// bar's panel.
scene::Image mapImage(int w, int h) {
  scene::Image image(w + kColourBarWidth, h, {"R", "G", "B"});
  for (int y = 0; y < h; ++y)
    for (int x = w; x < image.width(); ++x) put(image, x, y, kPanel);
  return image;
}

// Calls row(y) for every row, rows in parallel.
template <class Row>
void forEachRow(int h, Row row) {
  const auto rowsOf = [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) row(y);
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, h, 16), scene::atIsa(scene::kernelIsa(), rowsOf));
}

// The largest finite value (at least 0) of f(p) over the pixels, rows in parallel (max is
// exact in any order). The loop has no branch, so that it vectorizes.
template <class Value>
double largestFinite(int w, int h, Value f) {
  return tbb::parallel_reduce(
      tbb::blocked_range<int>(0, h, 16), 0.0,
      [&](const tbb::blocked_range<int>& rows, double largest) {
        for (int y = rows.begin(); y < rows.end(); ++y) {
          decltype(f(0)) rowLargest = 0;
          for (int x = 0; x < w; ++x) {
            const auto v = f(std::size_t(y) * w + x);
            rowLargest = std::max(rowLargest, std::fabs(v) < INFINITY ? v : 0);  // NaN and ±Inf: 0
          }
          largest = std::max(largest, double(rowLargest));
        }
        return largest;
      },
      [](double a, double b) { return std::max(a, b); });
}

// The colour bar in the columns right of a w-wide map: `colour(f)` for f from 1 (top) to 0
// (bottom), labelled with the values at the top, middle and bottom.
template <class Colour>
void colourBar(scene::Image& image, int w, Colour colour, const std::array<std::string, 3>& labels) {
  const int h = image.height();
  const auto [x0, x1, top, bottom] = colourBarOf(w, h);
  for (int y = top; y <= bottom; ++y) {
    const float f = bottom > top ? float(bottom - y) / float(bottom - top) : 1.0f;
    const scene::Rgb c = colour(f);
    for (int x = x0; x < x1; ++x) put(image, x, y, c);
  }
  const int tx = x1 + 6;
  scene::drawText(image, tx, top, labels[0], kTextSize, kText);
  if (h >= 4 * kTextSize) scene::drawText(image, tx, (top + bottom) / 2 - kTextSize / 2, labels[1], kTextSize, kText);
  if (h >= 2 * kTextSize) scene::drawText(image, tx, bottom - kTextSize, labels[2], kTextSize, kText);
}

std::string number(double v) { return fmt::format("{:.3g}", v); }

}  // namespace

ColourBar colourBarOf(int w, int h) {
  const int top = std::min(8, h / 8);
  return {w + 10, w + 30, top, h - 1 - top};
}

scene::Image heatmap(const ImagePair& pair, const HeatmapOptions& options) {
  const int w = pair.width(), h = pair.height();
  std::array<const float*, 3> ref, test;
  for (int c = 0; c < 3; ++c) ref[c] = pair.plane(false, Channel(c)), test[c] = pair.plane(true, Channel(c));
  scene::BigArray<float> delta(pair.pixels());
  const double largest = largestFinite(w, h, [&](std::size_t p) {
    const float r = std::fabs(test[0][p] - ref[0][p]), g = std::fabs(test[1][p] - ref[1][p]),
                b = std::fabs(test[2][p] - ref[2][p]);
    // NaN where any channel's is (a sum of values ≥ 0 is NaN exactly then).
    return delta[p] = std::isnan(r + g + b) ? std::numeric_limits<float>::quiet_NaN() : std::max(std::max(r, g), b);
  });
  const double top = options.max > 0 ? options.max : (largest > 0 ? largest : 1.0);
  const double bottom = options.scale == HeatScale::Log ? top * std::pow(10.0, -options.decades) : 0.0;
  const std::vector<scene::Rgb> table = scene::colormap(options.colormap, 256);
  auto colour = [&](float f) {
    return table[std::size_t(std::clamp(f, 0.0f, 1.0f) * 255.0f + 0.5f)];
  };  // nearest entry
  auto fraction = [&](double d) {
    if (options.scale == HeatScale::Linear) return float(d / top);
    return d <= bottom ? 0.0f : float(std::log10(d / bottom) / std::log10(top / bottom));
  };

  scene::Image image = mapImage(w, h);
  forEachRow(h, [&](int y) {
    float* out = image.row(y);
    for (int x = 0; x < w; ++x) {
      const float d = delta[std::size_t(y) * w + x];
      const scene::Rgb c = std::isfinite(d) ? colour(fraction(d)) : kNonFinite;
      out[3 * x] = c[0], out[3 * x + 1] = c[1], out[3 * x + 2] = c[2];
    }
  });
  const double middle = options.scale == HeatScale::Linear ? top / 2 : std::sqrt(top * bottom);
  colourBar(image, w, colour, {number(top), number(middle), number(bottom)});
  return image;
}

scene::Image signedMap(const ImagePair& pair, const HeatmapOptions& options) {
  const int w = pair.width(), h = pair.height();
  const float* ref = pair.plane(false, Channel::Y);
  const float* test = pair.plane(true, Channel::Y);
  const double largest = largestFinite(w, h, [&](std::size_t p) { return std::fabs(double(test[p]) - ref[p]); });
  const double top = options.max > 0 ? options.max : (largest > 0 ? largest : 1.0);
  scene::Image image = mapImage(w, h);
  forEachRow(h, [&](int y) {
    float* out = image.row(y);
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * w + x;
      const double d = double(test[p]) - ref[p];
      const scene::Rgb c = std::isfinite(d) ? diverging(float(0.5 + 0.5 * d / top)) : kNonFinite;
      out[3 * x] = c[0], out[3 * x + 1] = c[1], out[3 * x + 2] = c[2];
    }
  });
  colourBar(image, w, diverging, {fmt::format("+{:.3g}", top), "0", fmt::format("-{:.3g}", top)});
  return image;
}

std::size_t mapPixels(int w, int h) { return std::size_t(w + kColourBarWidth) * std::size_t(h); }

std::size_t stripPixels(int w, int h) { return std::size_t(3 * w + kColourBarWidth) * std::size_t(h + kLabelBand); }

scene::Image strip(const ImagePair& pair, const scene::Image& map, std::string_view mapLabel) {
  const int w = pair.width(), h = pair.height();
  scene::Image image(2 * w + map.width(), h + kLabelBand, {"R", "G", "B"});
  fill(image, kPanel);
  for (int i = 0; i < 2; ++i)
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        scene::Rgb c;
        for (int ch = 0; ch < 3; ++ch) {
          const float v = pair.plane(i == 1, Channel(ch))[std::size_t(y) * w + x];
          c[std::size_t(ch)] =
              std::isfinite(v) ? scene::srgbFromLinear(std::clamp(v, 0.0f, 1.0f)) : kNonFinite[std::size_t(ch)];
        }
        put(image, i * w + x, y + kLabelBand, c);
      }
  for (int y = 0; y < map.height() && y < h; ++y)
    for (int x = 0; x < map.width(); ++x)
      put(image, 2 * w + x, y + kLabelBand, {map.at(x, y, 0), map.at(x, y, 1), map.at(x, y, 2)});
  const int y = (kLabelBand - kTextSize) / 2;
  scene::drawText(image, w / 2, y, "reference", kTextSize, kText, scene::TextAlign::Center);
  scene::drawText(image, w + w / 2, y, "test", kTextSize, kText, scene::TextAlign::Center);
  scene::drawText(image, 2 * w + map.width() / 2, y, mapLabel, kTextSize, kText, scene::TextAlign::Center);
  return image;
}

}  // namespace valo::compare
