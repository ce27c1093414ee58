#pragma once
// The agreement of a rasterized image with the ray-cast of the same technique, as the realtime
// issues define it: on pixels covered in both, away from edges that snapping may move, max
// |difference| <= 2e-4 and mean <= 2e-6, no NaN or Inf; every other difference within 1/256 px of
// an edge. Shared by the software and OpenGL backends' tests.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "realtime/raster_options.hpp"
#include "reference/agreement.hpp"
#include "scene/scene_file.hpp"

namespace valo::realtime {

inline reference::Surface surfaceOf(Shading shading) {
  return shading == Shading::Flat      ? reference::Surface::Flat
         : shading == Shading::Gouraud ? reference::Surface::Gouraud
         : shading == Shading::Scene   ? reference::Surface::Scene
                                       : reference::Surface::Phong;
}

// `img` against the ray-cast of the same technique (reference::measureAgreement); returns the
// interior max |difference|. `edgeDistance`: how far from an edge a centre may change owner.
// `against`: compare with this image instead of the reference's (another backend), the reference
// still deciding which differences lie at edges.
inline double expectMatchesRayCast(const scene::Scene& s, Shading shading, const scene::Image& img,
                                   const std::string& what, double edgeDistance = 1.0 / 256,
                                   bool snappedInterpolation = false, const scene::Image* against = nullptr) {
  const reference::Reference ref(s, {surfaceOf(shading)});
  const scene::Image rendered = against ? scene::Image() : ref.render().image;
  reference::AgreementOptions options;
  options.edgeDistance = edgeDistance;
  options.snappedInterpolation = snappedInterpolation;
  const reference::Agreement a = reference::measureAgreement(ref, against ? *against : rendered, img, options);
  EXPECT_EQ(a.nonFinite, 0u) << what;
  EXPECT_GT(a.interior, 1000u) << what;
  EXPECT_LE(a.maxError, 2e-4) << what << ": interior max |difference|, at pixel " << a.maxX << "," << a.maxY;
  EXPECT_LE(a.meanError, 2e-6) << what << ": interior mean |difference|";
  EXPECT_LT(a.atEdges, a.interior / 200) << what << ": pixels given to the neighbouring triangle";
  EXPECT_EQ(a.unexplainedCoverage, 0u) << what << ": pixel " << a.unexplainedX << "," << a.unexplainedY
                                       << " covered differently, not within the snapping distance of a silhouette ("
                                       << a.coverageDiffers << " pixels covered differently)";
  return a.maxError;
}

// Every data/ scene, and the test-name generator for (scene file, technique) parameters.
inline const std::string kDataScenes[] = {"thesis-sphere.json",
                                          "thesis-sphere-matte.json",
                                          "thesis-sphere-rot06.json",
                                          "thesis-sphere-rot12.json",
                                          "multi-object.json",
                                          "meshes.json",
                                          "mixed.json",
                                          "thesis-hybrid.json"};

// The thesis' literal definitions (scene/variants.hpp), one at a time, and the scenes each is
// checked on: the specular sphere, and the meshes (the cube's hard edges, the bunny's open base).
struct ThesisVariant {
  const char* name;
  scene::Variants variants;
};
inline const ThesisVariant kThesisVariants[] = {
    {"provoking", {scene::FlatNormal::Provoking, scene::VertexNormals::Own, scene::PhongNormal::Renormalized}},
    {"faceaverage", {scene::FlatNormal::Face, scene::VertexNormals::FaceAverage, scene::PhongNormal::Renormalized}},
    {"interpolated", {scene::FlatNormal::Face, scene::VertexNormals::Own, scene::PhongNormal::Interpolated}}};
inline const std::string kVariantScenes[] = {"thesis-sphere.json", "meshes.json"};

inline scene::Scene withVariants(scene::Scene s, const scene::Variants& v) {
  s.variants = v;
  for (scene::Object& o : s.objects) o.vertexNormals = v.vertexNormals;
  return s;
}

// Each of kVariantScenes with kThesisVariants[variant], drawn by `draw` (a function of the scene
// and the options), against the ray-cast of the same technique under the same variant.
template <typename Draw>
void expectVariantMatchesRayCast(const Draw& draw, int variant, Shading shading, double edgeDistance = 1.0 / 256,
                                 bool snappedInterpolation = false) {
  const ThesisVariant& v = kThesisVariants[variant];
  for (const std::string& file : kVariantScenes) {
    const scene::Scene s = withVariants(
        scene::loadScene(std::filesystem::path(VALO_DATA_DIR) / "scenes" / file, scene::DataPath({VALO_SHARED_MESHES})),
        v.variants);
    RasterOptions options;
    options.shading = shading;
    expectMatchesRayCast(s, shading, draw(s, options).image, file + " " + v.name + " " + shadingName(shading),
                         edgeDistance, snappedInterpolation);
  }
}

inline std::string variantAndShadingName(const ::testing::TestParamInfo<std::tuple<int, Shading>>& param) {
  return std::string(kThesisVariants[std::get<0>(param.param)].name) + "_" + shadingName(std::get<1>(param.param));
}

inline std::string sceneAndShadingName(const ::testing::TestParamInfo<std::tuple<std::string, Shading>>& param) {
  std::string name = std::get<0>(param.param);
  name = name.substr(0, name.find('.'));
  std::erase(name, '-');
  return name + "_" + shadingName(std::get<1>(param.param));
}

}  // namespace valo::realtime
