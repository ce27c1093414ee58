#include "compare/gate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"

namespace valo::compare {
namespace {

const std::vector<std::string> kMaskNames = {"all", "interior", "silhouette", "background"};
const std::vector<std::string> kChannelNames = {"rgb", "r", "g", "b", "y"};
const std::vector<std::string> kChannelMetrics = {"mae",   "mse", "rmse", "max", "psnr",      "relmse", "smape",
                                                  "p50",   "p95", "p99",  "p999", "nonfinite", "over"};
const std::vector<std::string> kImageMetrics = {"ssim", "flip"};

bool contains(const std::vector<std::string>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

std::optional<double> parseNumber(std::string_view text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Why parseNumber refused `text`: 1e-400 and 1e400 are numbers, only not doubles.
std::string notANumber(std::string_view text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range && end == text.data() + text.size())
    return fmt::format("'{}' is outside double's range (magnitudes from about 2.2e-308 to 1.8e308, or 0)", text);
  return fmt::format("'{}' is not a finite number", text);
}

[[noreturn]] void fail(const std::string& term, const std::string& message) {
  throw scene::InputError(fmt::format("gate term '{}': {}", term, message));
}

GateTerm parseTerm(const std::string& text) {
  GateTerm term;
  term.text = text;
  // The operator: the first of < <= > >= (two-character ones first).
  const auto at = text.find_first_of("<>");
  if (at == std::string::npos) fail(text, "no comparison (expected one of <, <=, >, >=)");
  const bool equal = at + 1 < text.size() && text[at + 1] == '=';
  term.op = text[at] == '<' ? (equal ? GateOp::LessEqual : GateOp::Less) : (equal ? GateOp::GreaterEqual : GateOp::Greater);
  const std::string lhs = trim(std::string_view(text).substr(0, at));
  const std::string rhs = trim(std::string_view(text).substr(at + (equal ? 2 : 1)));
  const auto bound = parseNumber(rhs);
  if (!bound) fail(text, notANumber(rhs));
  term.bound = *bound;

  // The path: dot-separated names; a '(' … ')' argument may hold dots (over(0.01)).
  std::vector<std::string> parts;
  std::string part;
  int depth = 0;
  for (char c : lhs) {
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (c == '.' && depth == 0) {
      parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  parts.push_back(part);
  if (depth != 0) fail(text, "unbalanced parentheses");
  std::size_t i = 0;
  if (i < parts.size() && contains(kMaskNames, parts[i])) term.mask = parts[i++];
  if (i < parts.size() && contains(kChannelNames, parts[i])) term.channel = parts[i++];
  if (i >= parts.size() || parts[i].empty()) fail(text, "no metric named");
  std::string metric = parts[i++];
  if (metric.rfind("over(", 0) == 0 && metric.back() == ')') {
    const auto t = parseNumber(std::string_view(metric).substr(5, metric.size() - 6));
    if (!t || *t < 0) fail(text, fmt::format("over(T) needs a finite threshold T ≥ 0 (got '{}')", metric));
    term.overThreshold = *t;
    metric = "over";
  } else if (metric == "over") {
    fail(text, "over needs a threshold: over(T)");
  }
  term.metric = metric;
  if (contains(kImageMetrics, metric)) {
    if (!term.channel.empty()) fail(text, fmt::format("{} is computed on the image, not per channel", metric));
  } else if (contains(kChannelMetrics, metric)) {
    if (term.channel.empty()) term.channel = "rgb";
  } else {
    fail(text, fmt::format("unknown metric '{}' (known: {}, {}; masks: {}; channels: {})", metric,
                           fmt::join(kChannelMetrics, ", "), fmt::join(kImageMetrics, ", "), fmt::join(kMaskNames, ", "),
                           fmt::join(kChannelNames, ", ")));
  }
  const std::vector<std::string> statistics = metric == "over"   ? std::vector<std::string>{"fraction", "count"}
                                              : metric == "flip" ? std::vector<std::string>{"mean", "max"}
                                              : metric == "ssim" ? std::vector<std::string>{"mean"}
                                                                 : std::vector<std::string>{};
  if (i < parts.size()) {
    if (!contains(statistics, parts[i]))
      fail(text, statistics.empty() ? fmt::format("{} has no statistic '{}'", metric, parts[i])
                                    : fmt::format("unknown statistic '{}' of {} (known: {})", parts[i], metric,
                                                  fmt::join(statistics, ", ")));
    term.statistic = parts[i++];
  } else if (!statistics.empty()) {
    term.statistic = statistics.front();
  }
  if (i < parts.size()) fail(text, fmt::format("unexpected '{}' after the metric", parts[i]));
  return term;
}

const char* opText(GateOp op) {
  switch (op) {
    case GateOp::Less: return "<";
    case GateOp::LessEqual: return "<=";
    case GateOp::Greater: return ">";
    case GateOp::GreaterEqual: return ">=";
  }
  return "?";
}

}  // namespace

std::vector<GateTerm> parseGate(std::string_view expression) {
  std::vector<GateTerm> terms;
  std::size_t begin = 0;
  while (begin <= expression.size()) {
    const std::size_t end = std::min(expression.find(',', begin), expression.size());
    const std::string text = trim(expression.substr(begin, end - begin));
    if (text.empty()) throw scene::InputError(fmt::format("gate '{}': empty term", expression));
    terms.push_back(parseTerm(text));
    begin = end + 1;
  }
  return terms;
}

std::vector<double> overThresholds(const std::vector<GateTerm>& terms) {
  std::vector<double> t;
  for (const GateTerm& term : terms)
    if (term.metric == "over") t.push_back(term.overThreshold);
  return t;
}

std::string thresholdKey(double threshold) { return fmt::format("{}", threshold); }

nlohmann::json jsonNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

std::optional<double> numberFromJson(const nlohmann::json& value) {
  if (value.is_number()) return value.get<double>();
  if (value == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (value == "inf") return std::numeric_limits<double>::infinity();
  if (value == "-inf") return -std::numeric_limits<double>::infinity();
  return std::nullopt;
}

std::optional<double> gateValue(const GateTerm& term, const nlohmann::json& metrics) {
  const auto mask = metrics.find(term.mask);
  if (mask == metrics.end()) return std::nullopt;
  const nlohmann::json* node = &*mask;
  if (!term.channel.empty()) {
    const auto channel = node->find(term.channel);
    if (channel == node->end()) return std::nullopt;
    node = &*channel;
  }
  const auto metric = node->find(term.metric);
  if (metric == node->end()) return std::nullopt;
  node = &*metric;
  if (term.metric == "over") {
    const auto t = node->find(thresholdKey(term.overThreshold));
    if (t == node->end()) return std::nullopt;
    node = &*t;
  }
  if (term.metric == "over" || term.metric == "flip") {
    const auto s = node->find(term.statistic);
    if (s == node->end()) return std::nullopt;
    node = &*s;
  }
  return numberFromJson(*node);
}

std::vector<GateResult> evaluateGate(const std::vector<GateTerm>& terms, const nlohmann::json& metrics) {
  std::vector<GateResult> results;
  for (const GateTerm& term : terms) {
    GateResult r{term.text, gateValue(term, metrics), false, ""};
    // Non-finite pixel values in the term's mask fail every term on it.
    std::size_t nonfinite = 0;
    if (const auto mask = metrics.find(term.mask); mask != metrics.end() && mask->contains("nonfinite_pixels"))
      nonfinite = (*mask)["nonfinite_pixels"].get<std::size_t>();
    if (!r.value) {
      r.reason = "no such value in the comparison";
    } else if (std::isnan(*r.value)) {
      r.reason = "value is NaN";
    } else if (nonfinite > 0 && term.metric != "nonfinite") {
      r.reason = fmt::format("{} pixels of mask {} hold NaN or Inf", nonfinite, term.mask);
    } else {
      const double v = *r.value, b = term.bound;
      r.pass = term.op == GateOp::Less        ? v < b
               : term.op == GateOp::LessEqual ? v <= b
               : term.op == GateOp::Greater   ? v > b
                                              : v >= b;
      if (!r.pass) r.reason = fmt::format("{:.6g} is not {} {:.6g}", v, opText(term.op), b);
    }
    results.push_back(std::move(r));
  }
  return results;
}

std::vector<GateResult> addGate(const std::vector<GateTerm>& terms, nlohmann::json& comparison) {
  std::vector<GateResult> results = evaluateGate(terms, comparison["metrics"]);
  bool pass = true;
  comparison["gates"] = nlohmann::json::array();
  for (const GateResult& r : results) {
    pass = pass && r.pass;
    comparison["gates"].push_back(
        {{"term", r.term}, {"value", r.value ? jsonNumber(*r.value) : nlohmann::json()}, {"pass", r.pass}, {"reason", r.reason}});
  }
  comparison["pass"] = pass;
  return results;
}

}  // namespace valo::compare
