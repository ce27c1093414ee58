#pragma once
// Metrics through their JSON and back (compare/metrics.hpp), as a suite's results and a
// baseline hold them: what a gate reads from a file must be what it reads from the comparison.
#include <string>

#include "compare/metrics.hpp"
#include "scene/json_reader.hpp"

namespace valo::compare {

inline Metrics throughJson(const Metrics& metrics) {
  const auto doc = scene::JsonDocument::parse(toJson(metrics).dump(), "metrics.json");
  return readMetrics(doc->root());
}

}  // namespace valo::compare
