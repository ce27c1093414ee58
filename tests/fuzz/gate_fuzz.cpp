// libFuzzer target: gate expressions (compare/gate.hpp), parsed and evaluated against a metrics
// document that holds numbers, NaN and a missing mask.
#include <cstdint>
#include <string>

#include "compare/gate.hpp"
#include "scene/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nlohmann::json metrics = nlohmann::json::parse(R"({
    "all": {"pixels": 10, "nonfinite_pixels": 0, "ssim": 0.99, "flip": {"mean": 0.01, "max": 0.2},
            "rgb": {"mae": 0.1, "rmse": 0.2, "max": 1, "p99": 0.5, "over": {"0.01": {"count": 3, "fraction": 0.3}}}},
    "interior": {"pixels": 5, "nonfinite_pixels": 1, "ssim": "nan", "rgb": {"rmse": "nan", "max": "inf"}}})");
  try {
    const auto terms = valo::compare::parseGate(std::string(reinterpret_cast<const char*>(data), size));
    valo::compare::evaluateGate(terms, metrics);
    valo::compare::overThresholds(terms);
  } catch (const valo::scene::InputError&) {
  }
  return 0;
}
