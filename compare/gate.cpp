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

// The stat channels in the order messages list them: pooled first.
std::vector<std::string> channelNames() {
  std::vector<std::string> names = {statChannelName(kPooled)};
  for (int c = 0; c < kPooled; ++c) names.emplace_back(statChannelName(c));
  return names;
}

std::optional<int> channelOf(std::string_view name) {
  for (int c = 0; c < kStatChannels; ++c)
    if (name == statChannelName(c)) return c;
  return std::nullopt;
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
  term.op =
      text[at] == '<' ? (equal ? GateOp::LessEqual : GateOp::Less) : (equal ? GateOp::GreaterEqual : GateOp::Greater);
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
  if (i < parts.size())
    if (const auto mask = scene::valueOf(kMaskNames, parts[i])) term.mask = *mask, ++i;
  std::optional<int> channel;
  if (i < parts.size() && (channel = channelOf(parts[i]))) ++i;
  if (i >= parts.size() || parts[i].empty()) fail(text, "no metric named");
  std::string name = parts[i++];
  if (name.rfind("over(", 0) == 0 && name.back() == ')') {
    const auto t = parseNumber(std::string_view(name).substr(5, name.size() - 6));
    if (!t || *t < 0) fail(text, fmt::format("over(T) needs a finite threshold T ≥ 0 (got '{}')", name));
    term.overThreshold = *t;
    name = "over";
  } else if (name == "over") {
    fail(text, "over needs a threshold: over(T)");
  }
  const auto metric = scene::valueOf(kGateMetricNames, name);
  if (!metric)
    fail(text, fmt::format("unknown metric '{}' (known: {}; masks: {}; channels: {})", name,
                           fmt::join(scene::allNames(kGateMetricNames), ", "),
                           fmt::join(scene::allNames(kMaskNames), ", "), fmt::join(channelNames(), ", ")));
  term.metric = *metric;
  if (!perChannel(term.metric) && channel)
    fail(text, fmt::format("{} is computed on the image, not per channel", name));
  term.channel = channel.value_or(kPooled);
  using S = GateStatistic;
  const std::vector<S> statistics = term.metric == GateMetric::Over   ? std::vector<S>{S::Fraction, S::Count}
                                    : term.metric == GateMetric::Flip ? std::vector<S>{S::Mean, S::Max}
                                    : term.metric == GateMetric::Ssim ? std::vector<S>{S::Mean}
                                                                      : std::vector<S>{};
  if (i < parts.size()) {
    const auto statistic = scene::valueOf(kGateStatisticNames, parts[i]);
    if (!statistic || std::find(statistics.begin(), statistics.end(), *statistic) == statistics.end()) {
      std::vector<std::string> known;
      for (S st : statistics) known.emplace_back(scene::nameOf(kGateStatisticNames, st));
      fail(text, statistics.empty()
                     ? fmt::format("{} has no statistic '{}'", name, parts[i])
                     : fmt::format("unknown statistic '{}' of {} (known: {})", parts[i], name, fmt::join(known, ", ")));
    }
    term.statistic = *statistic;
    ++i;
  } else if (!statistics.empty()) {
    term.statistic = statistics.front();
  }
  if (i < parts.size()) fail(text, fmt::format("unexpected '{}' after the metric", parts[i]));
  return term;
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
    if (term.metric == GateMetric::Over) t.push_back(term.overThreshold);
  return t;
}

std::optional<double> gateValue(const GateTerm& term, const Metrics& metrics) {
  const MaskMetrics& m = metrics[int(term.mask)];
  const ErrorStats& e = m.channels[term.channel];
  switch (term.metric) {
    case GateMetric::Mae:
      return e.mae;
    case GateMetric::Mse:
      return e.mse;
    case GateMetric::Rmse:
      return e.rmse;
    case GateMetric::Max:
      return e.max;
    case GateMetric::Psnr:
      return e.psnr;
    case GateMetric::Relmse:
      return e.relmse;
    case GateMetric::Smape:
      return e.smape;
    case GateMetric::P50:
      return e.percentiles[0];
    case GateMetric::P95:
      return e.percentiles[1];
    case GateMetric::P99:
      return e.percentiles[2];
    case GateMetric::P999:
      return e.percentiles[3];
    case GateMetric::Nonfinite:
      return double(e.nonfinite);
    case GateMetric::Over:
      for (const OverCount& o : e.over)
        if (o.threshold == term.overThreshold)
          return term.statistic == GateStatistic::Count ? double(o.pixels) : o.fraction;
      return std::nullopt;
    case GateMetric::Ssim:
      return m.ssim.mean;
    case GateMetric::Flip:
      if (!m.flip) return std::nullopt;
      return term.statistic == GateStatistic::Max ? m.flip->max : m.flip->mean;
  }
  return std::nullopt;
}

std::vector<GateResult> evaluateGate(const std::vector<GateTerm>& terms, const Metrics& metrics) {
  std::vector<GateResult> results;
  for (const GateTerm& term : terms) {
    GateResult r{term.text, gateValue(term, metrics), false, ""};
    // Non-finite pixel values in the term's mask fail every term on it.
    const std::size_t nonfinite = metrics[int(term.mask)].nonfinitePixels;
    if (!r.value) {
      r.reason = "no such value in the comparison";
    } else if (std::isnan(*r.value)) {
      r.reason = "value is NaN";
    } else if (nonfinite > 0 && term.metric != GateMetric::Nonfinite) {
      r.reason = fmt::format("{} pixels of mask {} hold NaN or Inf", nonfinite, maskName(term.mask));
    } else {
      const double v = *r.value, b = term.bound;
      r.pass = term.op == GateOp::Less        ? v < b
               : term.op == GateOp::LessEqual ? v <= b
               : term.op == GateOp::Greater   ? v > b
                                              : v >= b;
      if (!r.pass) r.reason = fmt::format("{:.6g} is not {} {:.6g}", v, scene::nameOf(kGateOpNames, term.op), b);
    }
    results.push_back(std::move(r));
  }
  return results;
}

nlohmann::json toJson(const std::vector<GateResult>& results) {
  nlohmann::json gates = nlohmann::json::array();
  for (const GateResult& r : results)
    gates.push_back({{"term", r.term}, {"value", jsonNumber(r.value)}, {"pass", r.pass}, {"reason", r.reason}});
  return gates;
}

std::vector<GateResult> readGateResults(const scene::JsonNode& node) {
  std::vector<GateResult> results;
  for (std::size_t i = 0, n = node.expectArray(); i < n; ++i) {
    const scene::JsonNode g = node[i];
    GateResult r;
    r.term = g.at("term").string();
    r.value = readOptionalNumber(g.at("value"));
    r.pass = g.at("pass").boolean();
    if (const auto reason = g.find("reason")) r.reason = reason->string();
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace valo::compare
