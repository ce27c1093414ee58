#include "scene/weld.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <numeric>

namespace valo::scene {

Welding weldPositions(std::span<const glm::vec3> positions) {
  // Sort indices by bit pattern and number the runs of equal keys: O(n log n), no hashing.
  using Key = std::array<std::uint32_t, 3>;
  const auto key = [&](std::uint32_t i) {
    const glm::vec3 p = positions[i] + glm::vec3(0.0f);  // -0 + 0 = +0
    return Key{std::bit_cast<std::uint32_t>(p.x), std::bit_cast<std::uint32_t>(p.y), std::bit_cast<std::uint32_t>(p.z)};
  };
  std::vector<std::uint32_t> order(positions.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Key ka = key(a), kb = key(b);
    return ka != kb ? ka < kb : a < b;
  });

  // Ids follow first appearance in the input, so welding is stable and deterministic.
  Welding w;
  w.idOf.assign(positions.size(), 0);
  std::vector<std::uint32_t> runFirst(positions.size());  // smallest input index of each run
  std::size_t i = 0;
  while (i < order.size()) {
    std::size_t j = i;
    while (j < order.size() && key(order[j]) == key(order[i])) ++j;
    for (std::size_t k = i; k < j; ++k) runFirst[order[k]] = order[i];
    i = j;
  }
  std::vector<std::uint32_t> idOfFirst(positions.size(), UINT32_MAX);
  for (std::uint32_t v = 0; v < positions.size(); ++v) {
    std::uint32_t& id = idOfFirst[runFirst[v]];
    if (id == UINT32_MAX) id = w.count++;
    w.idOf[v] = id;
  }
  return w;
}

}  // namespace valo::scene
