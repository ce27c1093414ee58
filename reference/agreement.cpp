#include "reference/agreement.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "scene/frame_channels.hpp"

namespace valo::reference {
namespace {

double relative(double difference, double value) { return difference / std::max(1.0, std::abs(value)); }

// The object the reference sees at image point (x, y); -1 for background.
long objectAt(const Reference& ray, double x, double y) {
  const auto s = ray.probe(x, y);
  return s ? long(s->object) : -1;
}

// A pixel covered in only one image must have its centre within `radius` of a silhouette: the
// reference's coverage (or object) changes within that distance, along one of 8 directions.
bool nearSilhouette(const Reference& ray, int x, int y, double radius) {
  const long centre = objectAt(ray, x + 0.5, y + 0.5);
  for (int k = 0; k < 8; ++k)
    if (objectAt(ray, x + 0.5 + radius * std::cos(k * M_PI / 4), y + 0.5 + radius * std::sin(k * M_PI / 4)) != centre)
      return true;
  return false;
}

// The centre lies within `radius` of an edge between triangles (snapping may give it to the
// triangle on the other side), and the frame's value lies within the values the reference takes
// within that distance, to the budget: the disagreement is snapping, not shading.
bool explainedBySnapping(const Reference& ray, int x, int y, const float* rgb, double radius, double budget) {
  const auto centre = ray.probe(x + 0.5, y + 0.5);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  bool edgeNearby = false;
  for (int k = 0; k < 9; ++k) {
    const auto s =
        k == 8 ? centre
               : ray.probe(x + 0.5 + radius * std::cos(k * M_PI / 4), y + 0.5 + radius * std::sin(k * M_PI / 4));
    if (!s) {
      edgeNearby = true;
      continue;
    }
    edgeNearby |= !centre || s->object != centre->object || s->triangle != centre->triangle;
    lo = glm::min(lo, s->terms.total()), hi = glm::max(hi, s->terms.total());
  }
  for (int c = 0; c < 3; ++c)
    if (!(rgb[c] >= lo[c] - budget * std::max(1.0, std::abs(lo[c])) &&
          rgb[c] <= hi[c] + budget * std::max(1.0, std::abs(hi[c]))))
      return false;
  return edgeNearby;
}

// The value shifted by at most twice its screen gradient times `distance`, the gradient measured
// on the reference by central differences (one-sided where the surface ends within h).
bool explainedBySnappedInterpolation(const Reference& ray, int x, int y, const float* rgb, double distance,
                                     double budget) {
  const double h = 0.25;
  const auto at = [&](double dx, double dy) -> std::optional<glm::dvec3> {
    const auto s = ray.probe(x + 0.5 + dx, y + 0.5 + dy);
    return s ? std::optional(s->terms.total()) : std::nullopt;
  };
  const auto c = at(0, 0), px = at(h, 0), nx = at(-h, 0), py = at(0, h), ny = at(0, -h);
  if (!c) return false;
  const auto derivative = [&](const auto& plus, const auto& minus, int k) {
    if (plus && minus) return ((*plus)[k] - (*minus)[k]) / (2 * h);
    if (plus) return ((*plus)[k] - (*c)[k]) / h;
    if (minus) return ((*c)[k] - (*minus)[k]) / h;
    return 0.0;
  };
  for (int k = 0; k < 3; ++k) {
    const double gradient = std::hypot(derivative(px, nx, k), derivative(py, ny, k));
    if (!(std::abs(rgb[k] - (*c)[k]) <= budget * std::max(1.0, std::abs((*c)[k])) + 2 * gradient * distance))
      return false;
  }
  return true;
}

}  // namespace

Agreement measureAgreement(const Reference& ray, const scene::Image& against, const scene::Image& frame,
                           const AgreementOptions& options) {
  // Probed at 1.5 times the edge distance: an edge at distance d is crossed along one of 8
  // directions within d sqrt(2).
  const double radius = 1.5 * options.edgeDistance;
  Agreement a;
  double sum = 0;
  const int stride = frame.channelCount();
  for (int y = 0; y < frame.height(); ++y)
    for (int x = 0; x < frame.width(); ++x) {
      const float* px = frame.row(y) + std::size_t(x) * stride;
      for (int c = 0; c < stride; ++c) a.nonFinite += !std::isfinite(px[c]);
      constexpr int kA = offset(scene::FrameChannel::A);  // both are frames renderers wrote
      const bool covered = frame.at(x, y, kA) > 0, refCovered = against.at(x, y, kA) > 0;
      if (covered && refCovered) {
        double d = 0, mean = 0;
        for (int c = 0; c < 3; ++c) {
          const double ref = against.at(x, y, c);
          const double e = relative(std::abs(double(px[c]) - ref), ref);
          d = std::max(d, std::isnan(e) ? INFINITY : e);
          mean += e / 3;
        }
        if (d > options.budget &&
            (explainedBySnapping(ray, x, y, px, radius, options.budget) ||
             (options.snappedInterpolation &&
              explainedBySnappedInterpolation(ray, x, y, px, options.edgeDistance, options.budget)))) {
          ++a.atEdges;
          continue;
        }
        ++a.interior;
        a.overBudget += d > options.budget;
        if (!(d <= a.maxError)) a.maxError = d, a.maxX = x, a.maxY = y;
        sum += mean;
      } else if (covered || refCovered) {
        ++a.coverageDiffers;
        if (!nearSilhouette(ray, x, y, radius) && a.unexplainedCoverage++ == 0) a.unexplainedX = x, a.unexplainedY = y;
      }
    }
  a.meanError = a.interior ? sum / double(a.interior) : 0;
  return a;
}

VisibilityDifference visibilityDifference(const scene::Image& a, const scene::Image& b) {
  const std::string_view idChannel = scene::channelName(scene::FrameChannel::Id);
  const int ia = a.channel(idChannel), ib = b.channel(idChannel);
  const auto id = [&](int x, int y) { return a.at(x, y, ia); };
  VisibilityDifference d;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (id(x, y) == b.at(x, y, ib)) continue;
      const bool boundary = (x > 0 && id(x - 1, y) != id(x, y)) || (x + 1 < a.width() && id(x + 1, y) != id(x, y)) ||
                            (y > 0 && id(x, y - 1) != id(x, y)) || (y + 1 < a.height() && id(x, y + 1) != id(x, y));
      if (boundary) continue;
      if (d.count++ == 0) d.x = x, d.y = y;
    }
  return d;
}

}  // namespace valo::reference
