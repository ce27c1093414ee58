// The lighting header against values computed by hand from the equations in docs/design.md.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "scene/lighting.hpp"

namespace valo::scene {
namespace {

using M = LightingModel;
const double kRoot2 = std::numbers::sqrt2;

Material testMaterial() {
  Material m;
  m.ka = {0.2, 0.3, 0.4};
  m.kd = {0.5, 0.5, 0.5};
  m.ks = {0.25, 0.25, 0.25};
  m.shininess = 2;
  return m;
}

// N = +z, viewer straight above, light 45 degrees off the normal.
struct Geometry {
  glm::dvec3 N{0, 0, 1}, V{0, 0, 1};
  LightSample<double> light{glm::normalize(glm::dvec3(1, 0, 1)), {1, 1, 1}};
};

TEST(Lighting, PhongMatchesHandComputedTerms) {
  Geometry s;
  LightingTerms<double> t;
  addLight<M::Phong>(t, testMaterial(), s.N, s.V, s.light);
  // N.L = 1/sqrt2; R = 2(N.L)N - L = (-1/sqrt2, 0, 1/sqrt2); V.R = 1/sqrt2; (1/sqrt2)^2 = 1/2.
  EXPECT_NEAR(t.diffuse.x, 0.5 / kRoot2, 1e-15);
  EXPECT_NEAR(t.specular.x, 0.25 * 0.5, 1e-15);
}

TEST(Lighting, BlinnPhongMatchesHandComputedTerms) {
  Geometry s;
  LightingTerms<double> t;
  addLight<M::BlinnPhong>(t, testMaterial(), s.N, s.V, s.light);
  // H bisects L and V: 22.5 degrees off N, so N.H = cos(pi/8) and (N.H)^2 = (1 + cos(pi/4)) / 2.
  EXPECT_NEAR(t.diffuse.x, 0.5 / kRoot2, 1e-15);
  EXPECT_NEAR(t.specular.x, 0.25 * (1 + 1 / kRoot2) / 2, 1e-15);
}

TEST(Lighting, LightBelowTheHorizonContributesNothing) {
  Geometry s;
  for (const glm::dvec3 L : {glm::dvec3(1, 0, 0), glm::normalize(glm::dvec3(1, 0, -0.1)), glm::dvec3(0, 0, -1)}) {
    // The viewer sits at the mirror direction, where a naive V.R would give a highlight.
    const glm::dvec3 V = glm::normalize(glm::dvec3(-L.x, -L.y, L.z));
    LightingTerms<double> phong, blinn;
    addLight<M::Phong>(phong, testMaterial(), s.N, V, {L, {1, 1, 1}});
    addLight<M::BlinnPhong>(blinn, testMaterial(), s.N, V, {L, {1, 1, 1}});
    EXPECT_EQ(phong.diffuse, glm::dvec3(0)) << "L = " << L.x << "," << L.y << "," << L.z;
    EXPECT_EQ(phong.specular, glm::dvec3(0));
    EXPECT_EQ(blinn.diffuse, glm::dvec3(0));
    EXPECT_EQ(blinn.specular, glm::dvec3(0));
  }
}

TEST(Lighting, LightOppositeTheViewerGivesNoSpecular) {
  // L = -V: Blinn's half vector is undefined; the light adds diffuse only (docs/design.md).
  const glm::dvec3 N(0, 0, 1), L(0, 0, 1), V(0, 0, -1);
  LightingTerms<double> blinn, phong;
  addLight<M::BlinnPhong>(blinn, testMaterial(), N, V, {L, {1, 1, 1}});
  addLight<M::Phong>(phong, testMaterial(), N, V, {L, {1, 1, 1}});
  EXPECT_EQ(blinn.diffuse.x, 0.5);
  EXPECT_EQ(blinn.specular, glm::dvec3(0));
  EXPECT_FALSE(std::isnan(blinn.specular.x));
  EXPECT_EQ(phong.specular, glm::dvec3(0));
}

TEST(Lighting, PointLightAttenuationAndDirection) {
  PointLight p{{0, 0, 2}, {3, 3, 3}, {1, 0.5, 0.25}};
  const LightSample<double> s = sampleLight(p, glm::dvec3(0));
  EXPECT_EQ(s.toLight, glm::dvec3(0, 0, 1));
  EXPECT_NEAR(s.intensity.x, 3.0 / (1 + 0.5 * 2 + 0.25 * 4), 1e-15);
  const LightSample<double> d = sampleLight(DirectionalLight{{0, -2, 0}, {1, 1, 1}}, glm::dvec3(5));
  EXPECT_EQ(d.toLight, glm::dvec3(0, 1, 0));
}

TEST(Lighting, PointLightAtTheShadedPointAddsNothing) {
  // Found by valo stress (point-light-on-surface): 0 / 0 gave L = NaN, hidden only by the N.L > 0 test.
  const PointLight p{{0.25, -1.5, 3}, {1, 1, 1}, {1, 0, 0}};
  const LightSample<double> d = sampleLight(p, p.position);
  const LightSample<float> f = sampleLight(PointLightT<float>{glm::vec3(p.position)}, glm::vec3(p.position));
  EXPECT_EQ(d.toLight, glm::dvec3(0));
  EXPECT_EQ(d.intensity, glm::dvec3(0));
  EXPECT_EQ(f.toLight, glm::vec3(0));
  EXPECT_EQ(f.intensity, glm::vec3(0));
  const std::vector<Light> lights = {p};
  const auto t =
      evaluateLighting<M::Phong>(testMaterial(), glm::dvec3(0), std::span(lights), p.position, {0, 0, 1}, {0, 0, 1});
  EXPECT_EQ(t.total(), glm::dvec3(0));
}

TEST(Lighting, WholeEquationSumsAmbientAndEveryLight) {
  const Material m = testMaterial();
  const std::vector<Light> lights = {DirectionalLight{{0, 0, -1}, {1, 1, 1}},
                                     DirectionalLight{{0, 0, -1}, {0.5, 0.5, 0.5}}};
  const glm::dvec3 ambient(0.1, 0.2, 0.3);
  const auto t = evaluateLighting<M::Phong>(m, ambient, std::span(lights), glm::dvec3(0), {0, 0, 1}, {0, 0, 1});
  // Light along N and viewer along N: N.L = 1 and V.R = 1 for both lights.
  EXPECT_NEAR(t.ambient.y, 0.3 * 0.2, 1e-15);
  EXPECT_NEAR(t.diffuse.x, 0.5 * 1.5, 1e-15);
  EXPECT_NEAR(t.specular.x, 0.25 * 1.5, 1e-15);
  EXPECT_NEAR(t.total().z, 0.4 * 0.3 + 0.75 + 0.375, 1e-15);
}

TEST(Lighting, FloatAgreesWithDoubleAndHugeExponentsUnderflowCleanly) {
  const glm::dvec3 N = glm::normalize(glm::dvec3(0.1, 0.2, 1)), V = glm::normalize(glm::dvec3(0.3, -0.1, 1));
  const LightSample<double> L{glm::normalize(glm::dvec3(-0.4, 0.5, 1)), {1, 1, 1}};
  for (double n : {1.0, 10.0, 100.0, 1e3, 1e5}) {
    Material m = testMaterial();
    m.shininess = n;
    LightingTerms<double> d;
    LightingTerms<float> f;
    addLight<M::Phong>(d, m, N, V, L);
    addLight<M::Phong>(f, m.cast<float>(), glm::vec3(N), glm::vec3(V),
                       LightSample<float>{glm::vec3(L.toLight), glm::vec3(1)});
    EXPECT_TRUE(std::isfinite(f.specular.x)) << "n = " << n;
    EXPECT_NEAR(f.specular.x, d.specular.x, 1e-6 + 1e-4 * d.specular.x) << "n = " << n;
    EXPECT_NEAR(f.diffuse.x, d.diffuse.x, 1e-6) << "n = " << n;
  }
}

}  // namespace
}  // namespace valo::scene
