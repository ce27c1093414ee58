#pragma once
// The hybrid (`--shading scene`, each object its own `"shading"`) checked against what it is made
// of, in every backend: each object's pixels are exactly those of the frame that draws every
// object with that object's technique. The oracle is the backend's single-technique frames, which
// the ray-cast tests hold to the reference; the hybrid may not change one value of them.
#include <functional>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "realtime/rasterizer.hpp"
#include "tests/hybrid_scene.hpp"
#include "tests/realtime/raycast_agreement.hpp"

namespace valo::realtime::test {

using DrawHybrid = std::function<RasterResult(const scene::Scene&, const RasterOptions&)>;

// Every channel of the hybrid frame (with AOVs) against the single-technique frames, bit for bit,
// on the pixels each object covers there; and the hybrid frame against the ray-cast of each object
// as its technique (`--surface scene`) with the backend's bounds (tests/realtime/raycast_agreement.hpp).
inline void expectEachObjectDrawnWithItsTechnique(const DrawHybrid& draw, const std::string& backend,
                                                  double edgeDistance, bool snappedInterpolation) {
  const scene::Scene s = valo::test::hybridScene();
  RasterOptions options;
  options.aov = true;
  options.shading = Shading::Scene;
  const scene::Image hybrid = draw(s, options).image;
  expectMatchesRayCast(s, Shading::Scene, hybrid, backend + " hybrid", edgeDistance, snappedInterpolation);
  const int id = hybrid.channel("id");
  ASSERT_GE(id, 0);
  std::size_t checked[3] = {};
  for (const Shading technique : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    options.shading = technique;
    const scene::Image single = draw(s, options).image;
    for (int y = 0; y < hybrid.height(); ++y)
      for (int x = 0; x < hybrid.width(); ++x) {
        const float object = hybrid.at(x, y, id);
        if (object < 0 || objectShading(Shading::Scene, s.objects[std::size_t(object)].shading) != technique) continue;
        ++checked[int(technique)];
        for (int c = 0; c < hybrid.channelCount(); ++c)
          if (hybrid.at(x, y, c) != single.at(x, y, c)) {
            ADD_FAILURE() << fmt::format("{}: pixel {},{} of object '{}' ({}), channel {}: hybrid {} but {} alone {}",
                                         backend, x, y, s.objects[std::size_t(object)].name, shadingName(technique),
                                         hybrid.channels()[std::size_t(c)], hybrid.at(x, y, c), shadingName(technique),
                                         single.at(x, y, c));
            return;
          }
      }
  }
  for (int t = 0; t < 3; ++t)
    EXPECT_GT(checked[t], 5000u) << backend << ": pixels of the " << shadingName(Shading(t)) << " object";
}

}  // namespace valo::realtime::test
