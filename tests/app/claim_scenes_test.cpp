// The scenes `valo figures --scene` derives (app/studies/claim_scenes.hpp): each derivation
// checked against what it promises, on scenes built here.
#include <memory>

#include <gtest/gtest.h>

#include "app/studies/claim_scenes.hpp"
#include "scene/tessellation.hpp"

namespace {

using valo::scene::Object, valo::scene::Scene, valo::scene::Technique;
using valo::studies::deriveClaimScenes, valo::studies::rotationTurnDeg, valo::studies::sideBySide;

Object sphere(const char* name, double x, double ks) {
  Object o;
  o.name = name;
  o.shape = valo::scene::Sphere{{x, 0, 0}, 1};
  o.tessellation = valo::scene::UvSphereTessellation{20, 10};
  o.material.ks = glm::dvec3(ks);
  o.material.shininess = 12;
  return o;
}

TEST(ClaimScenes, AMatteSceneGetsAHighlightAndItsMatteTwinHasNone) {
  Scene s;
  s.objects = {sphere("a", 0, 0)};
  const auto c = deriveClaimScenes(s);
  EXPECT_EQ(c.specular.objects[0].material.ks, glm::dvec3(0.5));
  EXPECT_EQ(c.specular.objects[0].material.shininess, 30);
  EXPECT_EQ(c.matte.objects[0].material.ks, glm::dvec3(0));
  EXPECT_EQ(c.matte.objects[0].material.kd, s.objects[0].material.kd) << "only the specular term changes";
}

TEST(ClaimScenes, MatteAndSpecularObjectsMakeTheHybridByTheirMaterial) {
  Scene s;
  s.objects = {sphere("matte", -1.5, 0), sphere("shiny", 1.5, 0.4)};
  const auto c = deriveClaimScenes(s);
  ASSERT_EQ(c.hybrid.objects.size(), 2u);
  EXPECT_EQ(c.hybrid.objects[0].shading, Technique::Gouraud);
  EXPECT_EQ(c.hybrid.objects[1].shading, Technique::Phong);
  EXPECT_EQ(c.specular.objects[1].material.ks, glm::dvec3(0.4)) << "a scene with specular is kept";
}

TEST(ClaimScenes, TheScenesOwnShadingKeysAreKept) {
  Scene s;
  s.objects = {sphere("a", -1.5, 0.4), sphere("b", 1.5, 0.4)};
  s.objects[0].shading = Technique::Flat;
  const auto c = deriveClaimScenes(s);
  EXPECT_EQ(c.hybrid.objects[0].shading, Technique::Flat);
  EXPECT_EQ(c.hybrid.objects[1].shading, valo::scene::kDefaultTechnique);
}

// One specular sphere: its Phong self beside a matte Gouraud twin, mirrored about the camera's
// view axis and a fifth of a diameter apart, the camera twice as wide.
TEST(ClaimScenes, OneKindOfObjectMakesTwinsSideBySide) {
  Scene s;
  s.camera.position = {0, 0, 6};
  s.objects = {sphere("a", 0, 0.4)};
  const auto c = deriveClaimScenes(s);
  ASSERT_EQ(c.hybrid.objects.size(), 2u);
  EXPECT_EQ(c.hybrid.camera.width, 2 * s.camera.width);
  EXPECT_EQ(c.hybrid.camera.height, s.camera.height);
  const Object &left = c.hybrid.objects[0], &right = c.hybrid.objects[1];
  EXPECT_EQ(left.shading, Technique::Phong);
  EXPECT_EQ(right.shading, Technique::Gouraud);
  EXPECT_EQ(right.material.ks, glm::dvec3(0));
  const glm::dvec3 a = valo::scene::objectMesh(left).bounds().max, b = valo::scene::objectMesh(right).bounds().max;
  // The tessellated sphere's width is at most 2 (its vertices lie on the unit sphere).
  const double width = valo::scene::objectMesh(left).bounds().max.x - valo::scene::objectMesh(left).bounds().min.x;
  EXPECT_NEAR(b.x - a.x, 1.2 * width, 1e-6);
  EXPECT_NEAR(left.transform.translate.x, -right.transform.translate.x, 1e-12);
}

TEST(ClaimScenes, SideBySideKeepsEveryObjectOncePerCopy) {
  Scene s;
  s.objects = {sphere("a", -1.5, 0.4), sphere("b", 1.5, 0)};
  int adjusted = 0;
  const Scene three = sideBySide(s, 3, [&](Object&, int) { ++adjusted; });
  EXPECT_EQ(three.objects.size(), 6u);
  EXPECT_EQ(adjusted, 6);
  EXPECT_EQ(three.camera.width, 3 * s.camera.width);
}

// A UV sphere repeats after one segment; a mesh's turn is its mean edge over its radius. The
// tessellated sphere seen as a mesh: its edges are the segment's chords along meridians, shorter
// chords along rings towards the poles, and the quads' diagonals, so its turn lies within a
// factor of 1.5 of one segment's.
TEST(ClaimScenes, TheTurnIsOneTrianglesWidth) {
  const Object uv = sphere("a", 0, 0.4);
  EXPECT_DOUBLE_EQ(rotationTurnDeg(uv), 18.0);
  Object mesh = uv;
  valo::scene::MeshShape shape;
  shape.path = "sphere.obj";
  shape.mesh = std::make_shared<const valo::scene::Mesh>(valo::scene::objectMesh(uv));
  mesh.shape = shape;
  const double turn = rotationTurnDeg(mesh);
  EXPECT_GT(turn, 18.0 / 1.5) << turn;
  EXPECT_LT(turn, 18.0 * 1.5) << turn;
}

}  // namespace
