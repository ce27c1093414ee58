#pragma once
// Gates: pass/fail expressions over the metrics (docs/compare.md, "Gates").
//
//   interior.max<2e-4,interior.rmse<1e-5,flip.mean<0.05,over(0.01).fraction<0.001
//
// A term is [mask.][channel.]metric[.statistic] OP number with OP one of < <= > >=. The mask
// defaults to "all", the channel to "rgb" (R, G, B pooled). A term fails when its value is NaN,
// when its mask holds a non-finite value (NaN never passes), or when the comparison is false.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace valo::compare {

enum class GateOp { Less, LessEqual, Greater, GreaterEqual };

struct GateTerm {
  std::string text;      // as written
  std::string mask = "all";
  std::string channel;   // "" for ssim and flip
  std::string metric;    // mae, rmse, ..., over, ssim, flip
  std::string statistic; // over: count|fraction; flip: mean|max; else ""
  double overThreshold = 0;
  GateOp op = GateOp::Less;
  double bound = 0;
};

// Parses a comma-separated gate. Throws scene::InputError naming the term and what is wrong.
std::vector<GateTerm> parseGate(std::string_view expression);

// The over(T) thresholds the terms need computed.
std::vector<double> overThresholds(const std::vector<GateTerm>& terms);

// The value a term reads from a comparison's "metrics" JSON object (compare.hpp), or nullopt
// when it is absent; NaN and ±Inf are stored in the JSON as the strings "nan", "inf", "-inf".
std::optional<double> gateValue(const GateTerm& term, const nlohmann::json& metrics);

struct GateResult {
  std::string term;
  std::optional<double> value;
  bool pass = false;
  std::string reason;  // why it failed; "" when it passed
};

std::vector<GateResult> evaluateGate(const std::vector<GateTerm>& terms, const nlohmann::json& metrics);

// Evaluates `terms` on a comparison's JSON (compare.hpp) and adds "gates" (each term with its value,
// pass and reason) and "pass" (every term passed) to it. Returns the results.
std::vector<GateResult> addGate(const std::vector<GateTerm>& terms, nlohmann::json& comparison);

// JSON number or, for NaN and ±Inf (which JSON lacks), the strings above; and back.
nlohmann::json jsonNumber(double value);
std::optional<double> numberFromJson(const nlohmann::json& value);
// The key of an over(T) threshold in the JSON: T's shortest round-trip decimal form.
std::string thresholdKey(double threshold);

}  // namespace valo::compare
