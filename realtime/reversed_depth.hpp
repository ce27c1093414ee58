#pragma once
// Reversed-Z depth, as both backends store it (docs/realtime.md, "Depth"): window depth
// d = A / w + B with w the view depth, 1 at the near plane and 0 at the far plane, in a 32-bit
// float buffer cleared to 0 and tested GREATER. Float's exponent then spends its precision where
// perspective crowds depth, near the far plane: d's relative resolution is about 2^-24 at every
// depth, where GL's default [-1, 1] mapping stored as 1 - n/w loses all but 2^-24 * w / n of it
// (valo stress, near-far-1e6). GL gets the same values through glClipControl(GL_ZERO_TO_ONE) and
// z_clip = A + B w (Reed, "Depth precision visualized", 2015; GL 4.6 §13.7).
#include "scene/camera.hpp"

namespace valo::realtime {

struct ReversedDepth {
  double a = 0, b = 0;

  static ReversedDepth of(const scene::Camera& camera) {
    const double n = camera.near, f = camera.far;
    return {n * f / (f - n), -n / (f - n)};
  }
  double window(double invW) const { return a * invW + b; }
};

}  // namespace valo::realtime
