// The SIMD lighting (scene/lighting_lanes.hpp) against the scalar LightingKernel::shade it claims
// to compute operation for operation, lane by lane, for every specialization of the kernel, in
// float (the rasterizer, 8 and 16 lanes) and double (the reference). Ambient and diffuse use the same operations
// in the same order, so they must be bit-identical. The specular term differs only by the power:
// the lanes' float pow is exp2(n log2 x) (tests/scene/lanes_test.cpp holds it to 2e-5 relative,
// 1e-7 absolute), double lanes take valo's own pow (within 2 ulp of glibc's), and a power whose
// base is below 2^(min_exponent/n) is 0 in the lanes where the scalar pow returns a subnormal.
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "scene/lighting_lanes.hpp"

namespace valo::scene {
namespace {

template <typename T>
Vec3<T> unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  const glm::dvec3 v(g(rng), g(rng), g(rng));
  return Vec3<T>(glm::normalize(v));
}

template <typename T>
PreparedLights<T> lightsFor(std::mt19937& rng, LightSet set) {
  std::uniform_real_distribution<double> u(0.1, 2.0);
  Scene s;
  s.ambient = {0.1, 0.2, 0.05};
  const int directional = set == LightSet::SingleDirectional ? 1 : 2;
  for (int i = 0; i < directional; ++i)
    s.lights.push_back(DirectionalLight{glm::dvec3(unit<double>(rng)), {u(rng), u(rng), u(rng)}});
  if (set == LightSet::Mixed)
    for (int i = 0; i < 2; ++i)
      s.lights.push_back(
          PointLight{{u(rng), u(rng), -u(rng)}, {u(rng), u(rng), u(rng)}, {1, 0.1 * u(rng), 0.01 * u(rng)}});
  return PreparedLights<T>::of(s);
}

// Scalar minus W lanes, per term, for many random points; fails naming the term, lane and values.
template <typename Kernel, typename T, int W>
void expectLanesMatchScalar(const std::string& name) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0), p(-1.0, 1.0);
  const double relPow = std::is_same_v<T, float> ? 2e-5 : 1e-14;
  const double absPow = std::is_same_v<T, float> ? 1e-7 : 1e-300;
  int checked = 0;
  for (int round = 0; round < 300; ++round) {
    const PreparedLights<T> lights = lightsFor<T>(rng, Kernel::lightSet);
    MaterialT<T> m;
    m.ka = Vec3<T>(u(rng), u(rng), u(rng));
    m.kd = Vec3<T>(u(rng), u(rng), u(rng));
    m.ks = Kernel::specular ? Vec3<T>(u(rng), u(rng), u(rng)) : Vec3<T>(0);
    m.shininess = T(std::array{1.0, 8.0, 60.0, 1000.0}[round % 4]);
    const LaneMaterial<T> lane(m);
    Vec3<T> P[W], N[W], V[W];
    Vec3L<T, W> PL, NL, VL;
    for (int k = 0; k < W; ++k) {
      P[k] = Vec3<T>(p(rng), p(rng), p(rng)), N[k] = unit<T>(rng), V[k] = unit<T>(rng);
      if (k == 0) V[k] = N[k];  // the brightest highlight: R = V where L = N
      for (int c = 0; c < 3; ++c)
        component(PL, c)[k] = P[k][c], component(NL, c)[k] = N[k][c], component(VL, c)[k] = V[k][c];
    }
    const TermsL<T, W> lanes = shadeLanes<Kernel>(lights, lane, PL, NL, VL);
    for (int k = 0; k < W; ++k) {
      const LightingTerms<T> scalar = Kernel::shade(lights, m, P[k], N[k], V[k]);
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(component(lanes.ambient, c)[k], scalar.ambient[c])
            << name << " ambient, lane " << k << ", round " << round;
        ASSERT_EQ(component(lanes.diffuse, c)[k], scalar.diffuse[c])
            << name << " diffuse, lane " << k << ", round " << round;
        const double a = component(lanes.specular, c)[k], b = scalar.specular[c];
        const double bound = relPow * std::abs(b) + absPow * 4 + 2 * double(std::numeric_limits<T>::min());
        ASSERT_LE(std::abs(a - b), bound) << name << " specular, lane " << k << ", round " << round << ": lanes " << a
                                          << ", scalar " << b << ", n = " << m.shininess;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 300 * W * 3);
}

template <typename T, int W, LightingModel M, bool Specular, bool Ambient>
void everyLightSet(const std::string& type) {
  const std::string name =
      type + " " + lightingModelName(M) + (Specular ? " specular" : "") + (Ambient ? " ambient" : "");
  expectLanesMatchScalar<LightingKernel<M, Specular, Ambient, LightSet::SingleDirectional>, T, W>(name + " single");
  expectLanesMatchScalar<LightingKernel<M, Specular, Ambient, LightSet::Directional>, T, W>(name + " directional");
  expectLanesMatchScalar<LightingKernel<M, Specular, Ambient, LightSet::Mixed>, T, W>(name + " mixed");
}

template <typename T, int W = kLanes>
void everyKernel(const std::string& type) {
  everyLightSet<T, W, LightingModel::Phong, true, true>(type);
  everyLightSet<T, W, LightingModel::Phong, true, false>(type);
  everyLightSet<T, W, LightingModel::Phong, false, true>(type);
  everyLightSet<T, W, LightingModel::BlinnPhong, true, true>(type);
  everyLightSet<T, W, LightingModel::BlinnPhong, false, false>(type);
}

TEST(LightingLanes, FloatLanesComputeWhatTheScalarKernelComputes) { everyKernel<float>("float"); }
TEST(LightingLanes, DoubleLanesComputeWhatTheScalarKernelComputes) { everyKernel<double>("double"); }
// The rasterizer's per-pixel spans at AVX-512 (realtime/rasterizer.cpp), in the builds that
// compile them, a native build for AVX-512 (scene/isa.hpp, kWideRegisters).
#if defined(__AVX512F__)
TEST(LightingLanes, SixteenFloatLanesComputeWhatTheScalarKernelComputes) { everyKernel<float, 16>("float x16"); }
#endif

}  // namespace
}  // namespace valo::scene
