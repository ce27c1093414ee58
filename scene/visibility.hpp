#pragma once
// Which faces of an object are visible, and how a visible back face is lit: the one contract the
// reference and every rasterizer implement (docs/conventions.md, "Visibility"). A face is front
// where its geometric normal points towards the eye: for a triangle the counter-clockwise winding
// seen by the viewer, for an analytic shape its outward normal (a plane's `normal` side).

#include "scene/enum_names.hpp"

namespace valo::scene {

enum class CullMode {
  Back,   // back faces are not visible: the ray or the fragment passes on (GL's glCullFace default)
  Front,  // front faces are not visible
  None,   // both sides are visible
};

struct Visibility {
  CullMode cull = CullMode::Back;
  // A visible back face is lit with its normal flipped (GL's two-sided lighting); off, it is lit
  // with its normal as it is, which faces away from the viewer.
  bool twoSided = false;

  bool operator==(const Visibility&) const = default;
};

inline constexpr EnumNames<CullMode, 3> kCullModeNames{
    {{CullMode::Back, "back"}, {CullMode::Front, "front"}, {CullMode::None, "none"}}};
inline const char* cullModeName(CullMode mode) { return nameOf(kCullModeNames, mode); }

// Whether a surface met with d . n = `facing` (the ray against the geometric normal: negative on
// the front) is visible under `cull`. Edge-on (0) is neither side, culled by either mode.
constexpr bool visibleSide(CullMode cull, double facing) {
  return cull == CullMode::None || (cull == CullMode::Back ? facing < 0 : facing > 0);
}

}  // namespace valo::scene
