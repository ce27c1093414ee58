// The lighting kernel's operation counts (app/studies/operation_count.hpp) against counts derived
// by hand from the equations of docs/design.md, term by term; and the counted evaluation's colour
// against scene::evaluateLighting in double (another path through the same equations).
#include <gtest/gtest.h>

#include "app/studies/operation_count.hpp"

namespace {

using valo::scene::LightingModel;
using valo::studies::countLighting, valo::studies::LightKind, valo::studies::OperationCount;

// A vector's dot product: 3 multiplications, 2 additions.
constexpr OperationCount kDot{.add = 2, .mul = 3, .div = 0, .sqrt = 0, .pow = 0, .compare = 0};

OperationCount operator+(OperationCount a, const OperationCount& b) {
  a.add += b.add, a.mul += b.mul, a.div += b.div, a.sqrt += b.sqrt, a.pow += b.pow, a.compare += b.compare;
  return a;
}
OperationCount ops(long add, long mul, long div = 0, long sqrt = 0, long pow = 0, long compare = 0) {
  return {.add = add, .mul = mul, .div = div, .sqrt = sqrt, .pow = pow, .compare = compare};
}

// I = k_a I_a + I_v [k_d (N.L) + k_s base^n] for one lit light with its highlight on.
OperationCount byHand(LightingModel model, LightKind light) {
  OperationCount c = ops(0, 3);  // k_a I_a, per channel
  if (light == LightKind::Point) {
    // d = P_light − P; |d| (a dot and a root); the light is not at P (a comparison);
    // 1 / (c + l |d| + q |d|²): 3 multiplications, 2 additions, a division; L = d / |d| (3
    // divisions) and I_v = I · factor (3 multiplications).
    c = c + ops(3, 0) + kDot + ops(0, 0, 0, 1) + ops(0, 0, 0, 0, 0, 1) + ops(2, 3, 1) + ops(0, 3, 3);
  }
  c = c + kDot + ops(0, 0, 0, 0, 0, 1);  // N.L, and N.L > 0
  c = c + ops(3, 6);                     // diffuse += I_v k_d (N.L): 3 + 3 multiplications, 3 additions
  if (model == LightingModel::Phong) {
    c = c + ops(3, 1 + 3) + kDot;  // R = (2 N.L) N − L, then V.R
  } else {
    // L + V; its length (a dot and a root) and L + V ≠ 0 (a comparison); N.(L + V) / |L + V|.
    c = c + ops(3, 0) + kDot + ops(0, 0, 0, 1, 0, 1) + kDot + ops(0, 0, 1);
  }
  c = c + ops(0, 0, 0, 0, 0, 1);  // base > 0
  c = c + ops(3, 6, 0, 0, 1);     // specular += I_v k_s base^n
  return c;
}

void expectEqual(const OperationCount& counted, const OperationCount& expected, const char* what) {
  EXPECT_EQ(counted.add, expected.add) << what;
  EXPECT_EQ(counted.mul, expected.mul) << what;
  EXPECT_EQ(counted.div, expected.div) << what;
  EXPECT_EQ(counted.sqrt, expected.sqrt) << what;
  EXPECT_EQ(counted.pow, expected.pow) << what;
  EXPECT_EQ(counted.compare, expected.compare) << what;
}

TEST(OperationCount, EachEvaluationCostsWhatItsEquationSays) {
  for (const LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong})
    for (const LightKind light : {LightKind::Directional, LightKind::Point})
      expectEqual(countLighting(model, light).operations, byHand(model, light),
                  model == LightingModel::Phong ? (light == LightKind::Point ? "phong, point" : "phong, directional")
                                                : (light == LightKind::Point ? "blinn, point" : "blinn, directional"));
}

// With V per pixel, Blinn's half vector costs a root and a division that Phong's R does not: the
// thesis' argument (H constant) holds for a distant viewer and light only.
TEST(OperationCount, BlinnsHalfVectorCostsARootAndADivisionMore) {
  const OperationCount phong = countLighting(LightingModel::Phong, LightKind::Directional).operations;
  const OperationCount blinn = countLighting(LightingModel::BlinnPhong, LightKind::Directional).operations;
  EXPECT_EQ(blinn.sqrt - phong.sqrt, 1);
  EXPECT_EQ(blinn.div - phong.div, 1);
  EXPECT_EQ(blinn.mul, phong.mul - 1) << "Blinn: 2 dots; Phong: a dot and 2 N.L N";
}

TEST(OperationCount, TheCountedValueIsTheEquations) {
  valo::scene::Scene s;
  s.ambient = glm::dvec3(0.05, 0.1, 0.2);
  s.lights = {valo::scene::DirectionalLight{glm::dvec3(-0.3, -0.2, -1), glm::dvec3(0.9, 0.8, 0.7)},
              valo::scene::PointLight{glm::dvec3(1, 1, 3), glm::dvec3(0.5), glm::dvec3(1, 0.1, 0.02)}};
  valo::scene::Material m;
  m.kd = {0.6, 0.5, 0.4}, m.ks = {0.4, 0.4, 0.4}, m.shininess = 20;
  const glm::dvec3 P{0.1, 0.2, 0.97}, N = glm::normalize(P), V = glm::normalize(glm::dvec3(0, 0, 4) - P);
  for (const LightingModel model : {LightingModel::Phong, LightingModel::BlinnPhong}) {
    std::vector<valo::scene::Light> lights = s.lights;
    const glm::dvec3 expected = valo::scene::evaluateLighting<double>(model, m, s.ambient, lights, P, N, V).total();
    const glm::dvec3 colour = countLighting(model, s, m, P, N, V).colour;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(colour[c], expected[c], 1e-15) << c;
    EXPECT_GT(expected.x, m.ka.x * s.ambient.x) << "lit";
  }
}

}  // namespace
