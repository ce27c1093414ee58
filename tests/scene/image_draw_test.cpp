// Text drawing: inside the image it marks pixels; wholly outside (a label placed past an edge)
// it draws nothing and does not fail, where OpenImageIO's render_text alone asserts.
#include <algorithm>

#include <gtest/gtest.h>

#include "scene/image_draw.hpp"

namespace valo::scene {
namespace {

std::size_t lit(const Image& image) {
  return std::size_t(std::count_if(image.pixels().begin(), image.pixels().end(), [](float v) { return v > 0; }));
}

TEST(DrawText, InsideMarksPixelsOutsideDrawsNothing) {
  Image inside(64, 32);
  drawText(inside, 4, 4, "N", 16, {1, 1, 1});
  EXPECT_GT(lit(inside), 10u);
  for (const auto& [x, y] : {std::pair{-200, 4}, std::pair{500, 4}, std::pair{4, -100}, std::pair{4, 300}}) {
    Image outside(64, 32);
    drawText(outside, x, y, "N", 16, {1, 1, 1});
    EXPECT_EQ(lit(outside), 0u) << x << "," << y;
  }
}

}  // namespace
}  // namespace valo::scene
