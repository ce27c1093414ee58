#include "app/suite/expectation.hpp"

#include <fnmatch.h>
#include <sys/utsname.h>

#include <algorithm>

#include <fmt/format.h>

#include "app/suite/ignore_region.hpp"
#include "scene/error.hpp"

namespace valo::suite {
namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

// Splits `text` at each `separator`.
std::vector<std::string> split(const std::string& text, std::string_view separator) {
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t at = text.find(separator, begin);
    parts.push_back(text.substr(begin, at == std::string::npos ? std::string::npos : at - begin));
    if (at == std::string::npos) return parts;
    begin = at + separator.size();
  }
}

// "backend == gl && driver ~ llvmpipe || scene == hud": ORs of ANDs, && binding tighter.
std::vector<std::vector<Condition>> parseCondition(const scene::JsonNode& node) {
  const std::string text = node.string();
  std::vector<std::vector<Condition>> any;
  for (const std::string& alternative : split(text, "||")) {
    std::vector<Condition>& all = any.emplace_back();
    for (const std::string& part : split(alternative, "&&")) {
      Condition c;
      std::size_t at = std::string::npos;
      for (const char* op : {"==", "!=", "~"})
        if ((at = part.find(op)) != std::string::npos) {
          c.op = op;
          break;
        }
      if (at == std::string::npos)
        node.fail(fmt::format("'{}': expected KEY == VALUE, KEY != VALUE or KEY ~ TEXT", trim(part)));
      c.key = trim(part.substr(0, at));
      c.value = trim(part.substr(at + c.op.size()));
      if (std::find(kConditionKeys.begin(), kConditionKeys.end(), c.key) == kConditionKeys.end())
        node.fail(
            fmt::format("'{}': unknown key '{}' (known: {})", trim(part), c.key, fmt::join(kConditionKeys, ", ")));
      if (c.value.empty()) node.fail(fmt::format("'{}': no value to compare with", trim(part)));
      all.push_back(std::move(c));
    }
  }
  return any;
}

std::string valueOf(const std::string& key, const CaseResult& c, const std::string& platform) {
  if (key == "scene") return c.scene;
  if (key == "technique") return c.technique;
  if (key == "lighting") return c.lighting;
  if (key == "backend") return c.backend;
  if (key == "interpolation") return c.interpolation;
  if (key == "tessellation") return std::to_string(c.tessellation);
  if (key == "size") return fmt::format("{}x{}", c.width, c.height);
  if (key == "against") return c.against;
  if (key == "driver") return c.realtime ? c.realtime->driver : "";
  return platform;
}

bool matches(const Expectation& e, const CaseResult& c, const std::string& platform) {
  if (fnmatch(e.cases.c_str(), c.id.c_str(), 0) != 0) return false;
  if (e.when.empty()) return true;
  return std::any_of(e.when.begin(), e.when.end(), [&](const std::vector<Condition>& all) {
    return std::all_of(all.begin(), all.end(), [&](const Condition& k) {
      const std::string v = valueOf(k.key, c, platform);
      return k.op == "==" ? v == k.value : k.op == "!=" ? v != k.value : v.find(k.value) != std::string::npos;
    });
  });
}

}  // namespace

std::vector<Expectation> readExpectations(const scene::JsonNode& node) {
  std::vector<Expectation> out;
  for (std::size_t i = 0, n = node.expectArray(); i < n; ++i) {
    const scene::JsonNode e = node[i];
    e.expectObject({"cases", "when", "expect", "note", "expires"});
    Expectation x;
    if (const auto cases = e.find("cases")) x.cases = cases->string();
    if (const auto when = e.find("when")) x.when = parseCondition(*when);
    const std::string expect = e.at("expect").choice({"fail", "error", "random"});
    x.expect = expect == "fail" ? CaseStatus::Fail : expect == "error" ? CaseStatus::Error : CaseStatus::Flaky;
    x.note = e.at("note").string();
    if (trim(x.note).empty()) e.at("note").fail("must say why the failure is expected");
    x.expires = e.at("expires").string();
    if (!validDate(x.expires)) e.at("expires").fail(fmt::format("expected a date YYYY-MM-DD (got \"{}\")", x.expires));
    x.text = fmt::format("cases {}{}: expect {}", x.cases,
                         e.has("when") ? fmt::format(" when {}", e.at("when").string()) : "", expect);
    out.push_back(std::move(x));
  }
  return out;
}

std::string platformName() {
  utsname u{};
  if (uname(&u) != 0) return "unknown";
  std::string system = u.sysname;
  std::transform(system.begin(), system.end(), system.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
  return system + "-" + u.machine;
}

void applyExpectations(const std::vector<Expectation>& expectations, const std::string& platform,
                       const std::string& today, CaseResult& entry) {
  const auto e = std::find_if(expectations.begin(), expectations.end(),
                              [&](const Expectation& x) { return matches(x, entry, platform); });
  if (e == expectations.end()) return;
  const std::string why = fmt::format("{} (\"{}\", until {})", e->text, e->note, e->expires);
  if (today > e->expires) {
    // No longer applied: the case stands as it ran, and fails until the expectation is renewed.
    const std::string expired = fmt::format("expectation {} expired: renew the date or remove it", why);
    if (entry.status == CaseStatus::Error) {
      entry.error += "; " + expired;
    } else {
      entry.failures.push_back(expired);
      entry.status = CaseStatus::Fail;
    }
    return;
  }
  const CaseStatus s = entry.status;
  const bool expected =
      e->expect == CaseStatus::Flaky ? s != CaseStatus::Pass : s == e->expect || s == CaseStatus::Flaky;
  if (expected) {
    entry.status = CaseStatus::KnownFail;
    entry.warnings.push_back(fmt::format("known failure: {}", why));
  } else if (s == CaseStatus::Pass && e->expect != CaseStatus::Flaky) {
    entry.status = CaseStatus::Fail;
    entry.failures.push_back(fmt::format("an unexpected pass: {}; remove or narrow the expectation", why));
  }
}

}  // namespace valo::suite
