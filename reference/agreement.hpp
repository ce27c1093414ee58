#pragma once
// How a rasterized frame agrees with the ray-cast of the same technique on the same mesh: the
// implementation error (docs/design.md, question 1), with the differences that sub-pixel snapping
// explains set apart, since no shading code can remove them. Used by the realtime tests and by
// `valo stress` (docs/realtime.md, "Agreement with the ray-cast").

#include <cstddef>

#include "reference/reference.hpp"
#include "scene/image.hpp"

namespace valo::reference {

struct AgreementOptions {
  // A difference above this, relative to max(1, |reference|) so that HDR values get float's
  // relative precision, counts only where snapping does not explain it.
  double budget = 2e-4;
  // How far from an edge a pixel centre may change owner: 1/256 px for valo's rasterizer (vertices
  // transformed in double, then snapped); 2/256 for a driver that transforms in float.
  double edgeDistance = 1.0 / 256;
  // The driver interpolates attributes from its snapped vertices, which shifts every value by up
  // to its screen gradient times the snapping distance.
  bool snappedInterpolation = false;
};

struct Agreement {
  double maxError = 0;  // over interior pixels not explained by snapping, relative above 1
  int maxX = -1, maxY = -1;
  double meanError = 0;
  std::size_t interior = 0;                  // covered in both and counted
  std::size_t overBudget = 0;                // ... of which over the budget
  std::size_t atEdges = 0;                   // covered in both, over the budget, explained by snapping
  std::size_t coverageDiffers = 0;           // covered in one only
  std::size_t unexplainedCoverage = 0;       // ... with no silhouette within the snapping distance
  int unexplainedX = -1, unexplainedY = -1;  // the first of them
  std::size_t nonFinite = 0;                 // NaN or Inf in any channel of the frame
};

// `frame` against `against` (the ray-cast's own image, or another backend's frame), `ray` (the
// ray-cast of the frame's technique) deciding where the edges and silhouettes are.
Agreement measureAgreement(const Reference& ray, const scene::Image& against, const scene::Image& frame,
                           const AgreementOptions& options = {});

// Pixels where two images with an `id` channel (--aov; -1 for background) see different objects
// off any boundary of `a` (a 4-neighbour there sees another object or nothing): where snapping or
// a tessellation's deviation from the exact surface cannot have moved the boundary.
struct VisibilityDifference {
  std::size_t count = 0;
  int x = -1, y = -1;  // the first
};
VisibilityDifference visibilityDifference(const scene::Image& a, const scene::Image& b);

}  // namespace valo::reference
