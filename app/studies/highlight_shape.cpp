#include "app/studies/highlight_shape.hpp"

#include <cmath>
#include <numbers>

namespace valo::studies {

HighlightShape highlightShape(const std::vector<double>& values, int width, double threshold) {
  HighlightShape s;
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] > threshold) {
      ++s.area;
      sx += double(i % std::size_t(width)) + 0.5, sy += double(i / std::size_t(width)) + 0.5;
    }
  if (s.area == 0) return s;
  const double n = double(s.area);
  s.x = sx / n, s.y = sy / n;
  // Central second moments, sampled at the pixel centres (the midpoint rule for the region's).
  double mxx = 0, myy = 0, mxy = 0;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] > threshold) {
      const double dx = double(i % std::size_t(width)) + 0.5 - s.x, dy = double(i / std::size_t(width)) + 0.5 - s.y;
      mxx += dx * dx, myy += dy * dy, mxy += dx * dy;
    }
  mxx /= n, myy /= n, mxy /= n;
  const double mean = 0.5 * (mxx + myy), half = std::hypot(0.5 * (mxx - myy), mxy);
  const double major = mean + half, minor = mean - half;
  s.orientationDeg = 0.5 * std::atan2(2 * mxy, mxx - myy) * 180 / std::numbers::pi;
  if (s.orientationDeg <= -90) s.orientationDeg += 180;
  s.eccentricity = major > 0 ? std::sqrt(std::max(0.0, 1 - minor / major)) : 0;
  return s;
}

}  // namespace valo::studies
