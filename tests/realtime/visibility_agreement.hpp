#pragma once
// Whether two images see the same object at every pixel but on boundaries
// (reference::visibilityDifference), with the first difference reported.
#include <string>

#include <gtest/gtest.h>

#include "reference/agreement.hpp"

namespace valo::test {

inline std::size_t unexplainedIdDifferences(const scene::Image& a, const scene::Image& b, const std::string& what) {
  const reference::VisibilityDifference d = reference::visibilityDifference(a, b);
  if (d.count > 0)
    ADD_FAILURE() << what << ": " << d.count << " pixels see another object off any boundary, the first " << d.x << ","
                  << d.y << " (object " << a.at(d.x, d.y, a.channel("id")) << " in one, "
                  << b.at(d.x, d.y, b.channel("id")) << " in the other)";
  return d.count;
}

}  // namespace valo::test
