#pragma once
// Which pixels a conforming rasterizer may legally cover or leave uncovered: those whose centre
// lies within its sub-pixel precision of an edge of the geometry's coverage. OpenGL and Vulkan
// snap vertices to a grid of 2^-bits pixels (GL 4.6's SUBPIXEL_BITS and Vulkan's limit
// subPixelPrecisionBits, each at least 4) and break ties on an edge by rules of their own, so a
// pixel centre that close to an edge may fall on either side. The reference decides coverage at
// the exact geometry, so it can say which pixels those are; a suite leaves them out of the
// silhouette it judges (docs/gating.md, "Coverage ambiguity").

#include <cstdint>
#include <vector>

#include "reference/reference.hpp"

namespace valo::reference {

// For each pixel of a width × height frame (the reference's size) where `candidates` is
// non-zero: 1 when the coverage at its centre and at the eight points `delta` pixels away
// (along x, y and the diagonals) is not the same. Eight points find every straight edge closer
// than delta·cos(22.5°) ≈ 0.92·delta to the centre, and none farther than delta.
std::vector<std::uint8_t> ambiguousCoverage(const Reference& reference, int width, int height,
                                            const std::vector<std::uint8_t>& candidates, double delta);

}  // namespace valo::reference
