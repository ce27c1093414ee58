#pragma once
// Whether two images see the same object at every pixel: where their `id` channels differ (one
// covering and the other not, or two objects), the pixel must lie on a boundary of `a` (a
// 4-neighbour of another id), where snapping or the tessellation's deviation from the exact
// surface may move it. Returns how many pixels differ off a boundary, reporting the first few.
#include <string>

#include <gtest/gtest.h>

#include "scene/image.hpp"

namespace valo::test {

inline std::size_t unexplainedIdDifferences(const scene::Image& a, const scene::Image& b, const std::string& what) {
  const int ia = a.channel("id"), ib = b.channel("id");
  const auto id = [&](int x, int y) { return a.at(x, y, ia); };
  std::size_t unexplained = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      if (id(x, y) == b.at(x, y, ib)) continue;
      bool boundary = false;
      for (const auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        boundary |= nx >= 0 && ny >= 0 && nx < a.width() && ny < a.height() && id(nx, ny) != id(x, y);
      }
      if (!boundary && ++unexplained <= 3)
        ADD_FAILURE() << what << ": pixel " << x << "," << y << " sees object " << id(x, y) << " in one, " << b.at(x, y, ib)
                      << " in the other, off any boundary";
    }
  return unexplained;
}

}  // namespace valo::test
