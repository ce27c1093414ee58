#pragma once
// The thesis' literal definitions, where valo's defaults differ from them: a scene file's
// `"variants"` (docs/scene-format.md). Every renderer reads them from the scene, the reference's
// flat/gouraud/phong surfaces included, so that a variant's frame is still judged against its own
// ray-cast; `valo figures` measures what each departure costs against the exact surface.

#include "scene/enum_names.hpp"

namespace valo::scene {

// Which normal, at which point, lights a flat-shaded triangle.
enum class FlatNormal {
  Face,       // valo's: the face normal at the centroid
  Provoking,  // the first vertex's normal at that vertex: per-vertex lighting passed through GL's
              // `flat` qualifier (the provoking vertex, first-vertex convention, Vulkan's only)
};

// The vertex normals of every object.
enum class VertexNormals {
  Own,          // valo's: an analytic shape's exact normal; a mesh's own (file or angle-weighted)
  FaceAverage,  // the thesis': the plain mean of the adjacent faces' unit normals, renormalized
};

// The normal Phong shading lights a pixel with.
enum class PhongNormal {
  Renormalized,  // valo's: the interpolated vertex normals, renormalized
  Interpolated,  // the thesis' N_I: the interpolated normal as it is (shorter than 1 inside)
};

struct Variants {
  FlatNormal flatNormal = FlatNormal::Face;
  VertexNormals vertexNormals = VertexNormals::Own;
  PhongNormal phongNormal = PhongNormal::Renormalized;

  bool operator==(const Variants&) const = default;
};

inline constexpr EnumNames<FlatNormal, 2> kFlatNormalNames{
    {{FlatNormal::Face, "face"}, {FlatNormal::Provoking, "provoking-vertex"}}};
inline constexpr EnumNames<VertexNormals, 2> kVertexNormalsNames{
    {{VertexNormals::Own, "own"}, {VertexNormals::FaceAverage, "face-average"}}};
inline constexpr EnumNames<PhongNormal, 2> kPhongNormalNames{
    {{PhongNormal::Renormalized, "renormalized"}, {PhongNormal::Interpolated, "interpolated"}}};

}  // namespace valo::scene
