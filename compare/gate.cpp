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

// The operators of a term outside parentheses: where each is and which it is.
std::vector<std::pair<std::size_t, GateOp>> operatorsOf(const std::string& text) {
  std::vector<std::pair<std::size_t, GateOp>> ops;
  int depth = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (depth != 0 || (c != '<' && c != '>')) continue;
    const bool equal = i + 1 < text.size() && text[i + 1] == '=';
    ops.emplace_back(
        i, c == '<' ? (equal ? GateOp::LessEqual : GateOp::Less) : (equal ? GateOp::GreaterEqual : GateOp::Greater));
    if (equal) ++i;
  }
  return ops;
}

constexpr bool upward(GateOp op) { return op == GateOp::Less || op == GateOp::LessEqual; }
constexpr GateOp mirrored(GateOp op) {
  return op == GateOp::Less        ? GateOp::Greater
         : op == GateOp::LessEqual ? GateOp::GreaterEqual
         : op == GateOp::Greater   ? GateOp::Less
                                   : GateOp::LessEqual;
}
constexpr int width(GateOp op) { return op == GateOp::Less || op == GateOp::Greater ? 1 : 2; }

double boundOf(const std::string& text, std::string_view side) {
  const std::string number = trim(side);
  const auto bound = parseNumber(number);
  if (!bound) fail(text, notANumber(number));
  return *bound;
}

bool holds(double v, GateOp op, double b) {
  return op == GateOp::Less ? v < b : op == GateOp::LessEqual ? v <= b : op == GateOp::Greater ? v > b : v >= b;
}

// The arguments of NAME(A[,B]) as numbers, or nullopt when `part` is not a call of NAME.
std::optional<std::vector<std::optional<double>>> callOf(std::string_view part, std::string_view name) {
  if (part.size() < name.size() + 2 || part.substr(0, name.size()) != name || part[name.size()] != '(' ||
      part.back() != ')')
    return std::nullopt;
  std::vector<std::optional<double>> args;
  std::string_view inner = part.substr(name.size() + 1, part.size() - name.size() - 2);
  for (std::size_t begin = 0; begin <= inner.size();) {
    const std::size_t end = std::min(inner.find(',', begin), inner.size());
    args.push_back(parseNumber(trim(inner.substr(begin, end - begin))));
    begin = end + 1;
  }
  return args;
}

GateTerm parseTerm(const std::string& written) {
  GateTerm term;
  term.text = written;
  std::string text = written;
  if (text.rfind("warn:", 0) == 0) term.warn = true, text = trim(std::string_view(text).substr(5));
  const auto ops = operatorsOf(text);
  if (ops.empty()) fail(written, "no comparison (expected one of <, <=, >, >=)");
  if (ops.size() > 2) fail(written, "at most two comparisons: LOW < metric < HIGH");
  std::string lhs;
  if (ops.size() == 1) {
    const auto [at, op] = ops[0];
    term.op = op;
    term.bound = boundOf(written, std::string_view(text).substr(at + width(op)));
    lhs = trim(std::string_view(text).substr(0, at));
  } else {
    // LOW OP metric OP HIGH: both comparisons as conditions on the value.
    const auto [at0, op0] = ops[0];
    const auto [at1, op1] = ops[1];
    if (upward(op0) != upward(op1))
      fail(written, "a range's comparisons point the same way (LOW < metric < HIGH, or HIGH > metric > LOW)");
    const GateOp leftOp = mirrored(op0);
    const double left = boundOf(written, std::string_view(text).substr(0, at0));
    const double right = boundOf(written, std::string_view(text).substr(at1 + width(op1)));
    lhs = trim(std::string_view(text).substr(at0 + width(op0), at1 - at0 - width(op0)));
    term.op = op1, term.bound = right;
    term.tighterOp = leftOp, term.tighterBound = left;
  }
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
  if (depth != 0) fail(written, "unbalanced parentheses");
  std::size_t i = 0;
  if (i < parts.size())
    if (const auto mask = scene::valueOf(kMaskNames, parts[i])) term.mask = *mask, ++i;
  std::optional<int> channel;
  if (i < parts.size() && (channel = channelOf(parts[i]))) ++i;
  if (i >= parts.size() || parts[i].empty()) fail(written, "no metric named");
  std::string name = parts[i++];
  // The metrics that take arguments: over(T), local(N), shift(R,T).
  const auto integral = [](const std::optional<double>& v, int low, int high) {
    return v && *v == std::floor(*v) && *v >= low && *v <= high;
  };
  if (const auto args = callOf(name, "over")) {
    if (args->size() != 1 || !(*args)[0] || *(*args)[0] < 0)
      fail(written, fmt::format("over(T) needs a finite threshold T ≥ 0 (got '{}')", name));
    term.threshold = *(*args)[0];
    name = "over";
  } else if (const auto window = callOf(name, "local")) {
    if (window->size() != 1 || !integral((*window)[0], 1, kMaxLocalSize))
      fail(written, fmt::format("local(N) needs a window size N from 1 to {} (got '{}')", kMaxLocalSize, name));
    term.size = int(*(*window)[0]);
    name = "local";
  } else if (const auto shift = callOf(name, "shift")) {
    if (shift->size() != 2 || !integral((*shift)[0], 0, kMaxShiftRadius) || !(*shift)[1] || *(*shift)[1] < 0)
      fail(written, fmt::format("shift(R,T) needs a radius R from 0 to {} pixels and a finite threshold T ≥ 0 "
                                "(got '{}')",
                                kMaxShiftRadius, name));
    term.size = int(*(*shift)[0]);
    term.threshold = *(*shift)[1];
    name = "shift";
  } else if (const auto bias = callOf(name, "bias")) {
    if (bias->size() != 1 || !(*bias)[0] || !(*(*bias)[0] > 0 && *(*bias)[0] < 1))
      fail(written, fmt::format("bias(α) needs a significance α between 0 and 1, e.g. bias(0.01) (got '{}')", name));
    term.threshold = *(*bias)[0];
    name = "bias";
  } else if (name == "over" || name == "local" || name == "shift" || name == "bias") {
    fail(written, fmt::format("{} needs its arguments: {}", name,
                              name == "over"    ? "over(T)"
                              : name == "local" ? "local(N)"
                              : name == "shift" ? "shift(R,T)"
                                                : "bias(α)"));
  }
  const auto metric = scene::valueOf(kGateMetricNames, name);
  if (!metric)
    fail(written, fmt::format("unknown metric '{}' (known: {}; masks: {}; channels: {})", name,
                              fmt::join(scene::allNames(kGateMetricNames), ", "),
                              fmt::join(scene::allNames(kMaskNames), ", "), fmt::join(channelNames(), ", ")));
  term.metric = *metric;
  if (!perChannel(term.metric) && channel)
    fail(written, fmt::format("{} is computed on the image, not per channel", name));
  term.channel = channel.value_or(kPooled);
  using S = GateStatistic;
  const std::vector<S> statistics =
      term.metric == GateMetric::Over || term.metric == GateMetric::Shift   ? std::vector<S>{S::Fraction, S::Count}
      : term.metric == GateMetric::Bias                                     ? std::vector<S>{S::Count, S::Fraction}
      : term.metric == GateMetric::Flip                                     ? std::vector<S>{S::Mean, S::Max}
      : term.metric == GateMetric::Ssim || term.metric == GateMetric::Local ? std::vector<S>{S::Mean}
                                                                            : std::vector<S>{};
  if (i < parts.size()) {
    const auto statistic = scene::valueOf(kGateStatisticNames, parts[i]);
    if (!statistic || std::find(statistics.begin(), statistics.end(), *statistic) == statistics.end()) {
      std::vector<std::string> known;
      for (S st : statistics) known.emplace_back(scene::nameOf(kGateStatisticNames, st));
      fail(written, statistics.empty() ? fmt::format("{} has no statistic '{}'", name, parts[i])
                                       : fmt::format("unknown statistic '{}' of {} (known: {})", parts[i], name,
                                                     fmt::join(known, ", ")));
    }
    term.statistic = *statistic;
    ++i;
  } else if (!statistics.empty()) {
    term.statistic = statistics.front();
  }
  if (i < parts.size()) fail(written, fmt::format("unexpected '{}' after the metric", parts[i]));
  if (term.tighterOp) {
    // The budget is the bound on the worse side: above for an error, below for PSNR and SSIM.
    if (upward(term.op) != !higherIsBetter(term.metric)) {
      std::swap(term.op, *term.tighterOp);
      std::swap(term.bound, term.tighterBound);
    }
    if (!holds(term.tighterBound, term.op, term.bound) || term.tighterBound == term.bound)
      fail(written, fmt::format("the range from {} to {} holds no value", term.tighterBound, term.bound));
  }
  return term;
}

}  // namespace

std::vector<GateTerm> parseGate(std::string_view expression) {
  std::vector<GateTerm> terms;
  int depth = 0;
  for (std::size_t begin = 0, end = 0; end <= expression.size(); ++end) {
    const char c = end < expression.size() ? expression[end] : ',';
    depth += c == '(' ? 1 : c == ')' ? -1 : 0;
    if (c != ',' || (depth > 0 && end < expression.size())) continue;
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
    if (term.metric == GateMetric::Over) t.push_back(term.threshold);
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
        if (o.threshold == term.threshold)
          return term.statistic == GateStatistic::Count ? double(o.pixels) : o.fraction;
      return std::nullopt;
    case GateMetric::Local:
      for (const LocalError& l : e.local)
        if (l.size == term.size) return l.mean;
      return std::nullopt;
    case GateMetric::Bias:
      for (const BiasStats& b : m.bias)
        if (b.alpha == term.threshold) return term.statistic == GateStatistic::Fraction ? b.fraction : double(b.pixels);
      return std::nullopt;
    case GateMetric::Shift:
      for (const ShiftCount& c : m.shift)
        if (c.radius == term.size && c.threshold == term.threshold)
          return term.statistic == GateStatistic::Count ? double(c.pixels) : c.fraction;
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
    GateResult& r = results.emplace_back();
    r.term = term.text;
    r.value = gateValue(term, metrics);
    r.warn = term.warn;
    // Non-finite pixel values in the term's mask fail every term on it, warn: ones too.
    const std::size_t nonfinite = metrics[int(term.mask)].nonfinitePixels;
    bool decided = true;  // the value could be compared
    if (!r.value) {
      r.reason = "no such value in the comparison", decided = false;
    } else if (std::isnan(*r.value)) {
      r.reason = "value is NaN", decided = false;
    } else if (nonfinite > 0 && term.metric != GateMetric::Nonfinite) {
      r.reason = fmt::format("{} pixels of mask {} hold NaN or Inf", nonfinite, maskName(term.mask)), decided = false;
    } else if (const double v = *r.value; !holds(v, term.op, term.bound)) {
      r.reason = fmt::format("{:.6g} is not {} {:.6g}", v, scene::nameOf(kGateOpNames, term.op), term.bound);
    } else if (term.tighterOp && !holds(v, *term.tighterOp, term.tighterBound)) {
      r.outcome = GateOutcome::UnexpectedPass;
      r.reason = fmt::format("{:.6g} is not {} {:.6g}: better than the range expects, so it can be tightened", v,
                             scene::nameOf(kGateOpNames, *term.tighterOp), term.tighterBound);
    } else {
      r.outcome = GateOutcome::Pass;
    }
    r.pass = r.outcome == GateOutcome::Pass || (term.warn && decided);
  }
  return results;
}

nlohmann::json toJson(const std::vector<GateResult>& results) {
  nlohmann::json gates = nlohmann::json::array();
  for (const GateResult& r : results) {
    gates.push_back({{"term", r.term},
                     {"value", jsonNumber(r.value)},
                     {"pass", r.pass},
                     {"outcome", scene::nameOf(kGateOutcomeNames, r.outcome)},
                     {"reason", r.reason}});
    if (r.warn) gates.back()["warn"] = true;
  }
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
    r.outcome = r.pass ? GateOutcome::Pass : GateOutcome::Fail;  // results written before outcomes
    if (const auto outcome = g.find("outcome")) r.outcome = outcome->choice(kGateOutcomeNames);
    if (const auto warn = g.find("warn")) r.warn = warn->boolean();
    if (const auto reason = g.find("reason")) r.reason = reason->string();
    results.push_back(std::move(r));
  }
  return results;
}

}  // namespace valo::compare
