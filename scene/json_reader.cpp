#include "scene/json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "scene/error.hpp"
#include "scene/unit_vector.hpp"

namespace valo::scene {
namespace {

// An input iterator over the text that records how many characters the JSON lexer has consumed,
// so a SAX event can be mapped back to a line.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* begin, const char* p, std::size_t* consumed)
      : begin_(begin), p_(p), consumed_(consumed) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    *consumed_ = std::max(*consumed_, static_cast<std::size_t>(p_ - begin_));
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* begin_;
  const char* p_;
  std::size_t* consumed_;
};

// A SAX handler that follows the key path of every event and stops at the target.
class Locator {
 public:
  using json = nlohmann::json;
  Locator(const std::vector<PathStep>& target, const std::size_t* consumed) : target_(target), consumed_(consumed) {}

  bool null() { return value(); }
  bool boolean(bool) { return value(); }
  bool number_integer(json::number_integer_t) { return value(); }
  bool number_unsigned(json::number_unsigned_t) { return value(); }
  bool number_float(json::number_float_t, const std::string&) { return value(); }
  bool string(std::string&) { return value(); }
  bool binary(json::binary_t&) { return value(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    frames_.back().key = k;
    return !check();
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

  std::optional<std::size_t> found;

 private:
  struct Frame {
    bool array;
    std::size_t next = 0;
    std::string key;
  };

  // A value starts: in an array it is the next element (objects' members were checked at the key).
  bool value() {
    if (!frames_.empty() && frames_.back().array) {
      ++frames_.back().next;
      if (check()) return false;
    }
    return true;
  }
  bool open(bool array) {
    if (!value()) return false;
    frames_.push_back({array, 0, {}});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  bool check() {
    if (frames_.size() != target_.size()) return false;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const Frame& f = frames_[i];
      const PathStep& s = target_[i];
      if (f.array ? (!s.key.empty() || f.next - 1 != s.index) : f.key != s.key) return false;
    }
    found = *consumed_;
    return true;
  }

  const std::vector<PathStep>& target_;
  const std::size_t* consumed_;
  std::vector<Frame> frames_;
};

// A SAX handler that finds the first key repeated within one object (nlohmann::json keeps the
// last silently: a scene with two "ambient" keys would render with the second).
class DuplicateKeys {
 public:
  using json = nlohmann::json;
  explicit DuplicateKeys(const std::size_t* consumed) : consumed_(consumed) {}

  bool null() { return true; }
  bool boolean(bool) { return true; }
  bool number_integer(json::number_integer_t) { return true; }
  bool number_unsigned(json::number_unsigned_t) { return true; }
  bool number_float(json::number_float_t, const std::string&) { return true; }
  bool string(std::string&) { return true; }
  bool binary(json::binary_t&) { return true; }
  bool start_object(std::size_t) {
    objects_.emplace_back(std::in_place);
    return true;
  }
  bool start_array(std::size_t) {
    objects_.emplace_back(std::nullopt);
    return true;
  }
  bool end_object() {
    objects_.pop_back();
    return true;
  }
  bool end_array() { return end_object(); }
  bool key(std::string& k) {
    auto& keys = *objects_.back();
    const auto [it, added] = keys.try_emplace(k, *consumed_);
    if (added) return true;
    found = {k, it->second, *consumed_};
    return false;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

  struct Duplicate {
    std::string key;
    std::size_t first, second;  // characters consumed when each was read
  };
  std::optional<Duplicate> found;

 private:
  const std::size_t* consumed_;
  std::vector<std::optional<std::map<std::string, std::size_t>>> objects_;  // nullopt: an array
};

int lineAt(const std::string& text, std::size_t consumed) {
  const std::size_t end = consumed > 0 ? consumed - 1 : 0;
  return 1 + static_cast<int>(std::count(text.begin(),
                                         text.begin() + static_cast<std::ptrdiff_t>(std::min(end, text.size())), '\n'));
}

const char* typeName(const nlohmann::json& j) { return j.type_name(); }

}  // namespace

std::string formatNumber(double x) { return fmt::format("{:g}", x); }

std::shared_ptr<const JsonDocument> JsonDocument::load(const std::filesystem::path& file) {
  // Checked before opening: opening a FIFO would wait for a writer.
  if (const std::string why = notAFile(file); !why.empty()) throw InputError(fmt::format("{}: {}", file.string(), why));
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  return parse(std::move(text).str(), file);
}

std::shared_ptr<const JsonDocument> JsonDocument::parse(std::string text, std::filesystem::path file) {
  auto doc = std::make_shared<JsonDocument>();
  doc->file_ = std::move(file);
  doc->text_ = std::move(text);
  try {
    doc->root_ = nlohmann::json::parse(doc->text_);
  } catch (const nlohmann::json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: ..." without the prefix.
    std::string what = e.what();
    if (const auto close = what.find("] "); what.starts_with("[json") && close != std::string::npos)
      what.erase(0, close + 2);
    throw InputError(fmt::format("{}: {}", doc->file_.string(), what));
  } catch (const nlohmann::json::out_of_range& e) {
    // A literal beyond double's range ("number overflow parsing '1e999'"): name it and its line.
    const std::string what = e.what();
    const auto open = what.find('\''), close = what.rfind('\'');
    const std::string literal = open < close ? what.substr(open + 1, close - open - 1) : "";
    const auto at = literal.empty() ? std::string::npos : doc->text_.find(literal);
    const std::string where =
        at == std::string::npos
            ? doc->file_.string()
            : fmt::format(
                  "{}:{}", doc->file_.string(),
                  1 + std::count(doc->text_.begin(), doc->text_.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    throw InputError(fmt::format("{}: number out of range: {}", where, literal));
  }
  std::size_t consumed = 0;
  DuplicateKeys duplicates(&consumed);
  const char* begin = doc->text_.data();
  nlohmann::json::sax_parse(CountingIterator(begin, begin, &consumed),
                            CountingIterator(begin, begin + doc->text_.size(), &consumed), &duplicates);
  if (const auto& d = duplicates.found)
    throw InputError(fmt::format("{}:{}: duplicate key \"{}\" (also on line {}; JSON keeps only one of them)",
                                 doc->file_.string(), lineAt(doc->text_, d->second), d->key,
                                 lineAt(doc->text_, d->first)));
  return doc;
}

int JsonDocument::lineOf(const std::vector<PathStep>& path) const {
  if (path.empty()) return 1;
  std::size_t consumed = 0;
  Locator locator(path, &consumed);
  const char* begin = text_.data();
  nlohmann::json::sax_parse(CountingIterator(begin, begin, &consumed),
                            CountingIterator(begin, begin + text_.size(), &consumed), &locator);
  if (!locator.found) return 0;
  // The lexer has read the token and, after a number, one character beyond it: count the newlines
  // before the last character read.
  const std::size_t end = *locator.found > 0 ? *locator.found - 1 : 0;
  return 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

JsonNode JsonDocument::root() const {
  // The node keeps its document alive; documents are only made by load()/parse() as shared_ptr.
  return JsonNode(shared_from_this(), &root_, {});
}

std::string JsonNode::path() const {
  std::string s;
  for (const PathStep& step : path_) {
    if (step.key.empty())
      s += fmt::format("[{}]", step.index);
    else
      s += (s.empty() ? "" : ".") + step.key;
  }
  return s;
}

void JsonNode::fail(std::string_view message) const {
  const int line = doc_->lineOf(path_);
  const std::string where = line > 0 ? fmt::format("{}:{}", doc_->file().string(), line) : doc_->file().string();
  const std::string key = path_.empty() ? "" : path() + ": ";
  throw InputError(fmt::format("{}: {}{}", where, key, message));
}

void JsonNode::expectObject(std::initializer_list<std::string_view> allowed) const {
  if (!value_->is_object()) fail(fmt::format("must be an object (got {})", typeName(*value_)));
  for (const auto& [key, value] : value_->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    auto p = path_;
    p.push_back({key});
    JsonNode(doc_, &value, std::move(p)).fail(fmt::format("unknown key (expected one of: {})", list));
  }
}

std::vector<std::string> JsonNode::keys() const {
  if (!value_->is_object()) fail(fmt::format("must be an object (got {})", typeName(*value_)));
  std::vector<std::string> keys;
  for (const auto& [key, value] : value_->items()) keys.push_back(key);
  return keys;
}

JsonNode JsonNode::at(std::string_view key) const {
  if (auto node = find(key)) return *node;
  fail(fmt::format("missing required key \"{}\"", key));
}

std::optional<JsonNode> JsonNode::find(std::string_view key) const {
  if (!value_->is_object()) fail(fmt::format("must be an object (got {})", typeName(*value_)));
  const auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  auto p = path_;
  p.push_back({std::string(key)});
  return JsonNode(doc_, &*it, std::move(p));
}

std::size_t JsonNode::expectArray() const {
  if (!value_->is_array()) fail(fmt::format("must be an array (got {})", typeName(*value_)));
  return value_->size();
}

JsonNode JsonNode::operator[](std::size_t index) const {
  auto p = path_;
  p.push_back({"", index});
  return JsonNode(doc_, &(*value_)[index], std::move(p));
}

double JsonNode::number() const {
  if (!value_->is_number()) fail(fmt::format("must be a number (got {})", typeName(*value_)));
  const double x = value_->get<double>();
  if (!std::isfinite(x)) fail(fmt::format("must be a finite number (got {})", formatNumber(x)));
  return x;
}

double JsonNode::numberAbove(double bound) const {
  const double x = number();
  if (!(x > bound)) fail(fmt::format("must be > {} (got {})", formatNumber(bound), formatNumber(x)));
  return x;
}

double JsonNode::numberAtLeast(double bound) const {
  const double x = number();
  if (!(x >= bound)) fail(fmt::format("must be >= {} (got {})", formatNumber(bound), formatNumber(x)));
  return x;
}

int JsonNode::integer(int min, int max) const {
  if (value_->is_number_float()) {
    // JSON has one number type: 64.0 is the integer 64 (nlohmann keeps it as a double).
    const double x = value_->get<double>();
    if (!(std::isfinite(x) && x == std::floor(x))) fail(fmt::format("must be an integer (got {})", formatNumber(x)));
    if (x < min || x > max) fail(fmt::format("must be in {}..{} (got {})", min, max, formatNumber(x)));
    return static_cast<int>(x);
  }
  if (!value_->is_number_integer()) fail(fmt::format("must be an integer (got {})", typeName(*value_)));
  const long long x = value_->is_number_unsigned() && value_->get<unsigned long long>() > 1ull << 62
                          ? (1ll << 62)
                          : value_->get<long long>();
  if (x < min || x > max) fail(fmt::format("must be in {}..{} (got {})", min, max, x));
  return static_cast<int>(x);
}

std::uint64_t JsonNode::count() const {
  if (value_->is_number_unsigned()) return value_->get<std::uint64_t>();
  if (value_->is_number_float()) {
    const double x = value_->get<double>();
    if (std::isfinite(x) && x == std::floor(x) && x >= 0 && x < 0x1p64) return static_cast<std::uint64_t>(x);
  }
  fail(fmt::format("must be an integer ≥ 0 (got {})", value_->is_number() ? value_->dump() : typeName(*value_)));
}

bool JsonNode::boolean() const {
  if (!value_->is_boolean()) fail(fmt::format("must be true or false (got {})", typeName(*value_)));
  return value_->get<bool>();
}

std::string JsonNode::string() const {
  if (!value_->is_string()) fail(fmt::format("must be a string (got {})", typeName(*value_)));
  return value_->get<std::string>();
}

glm::dvec3 JsonNode::vec3() const {
  if (!value_->is_array() || value_->size() != 3)
    fail(value_->is_array() ? fmt::format("must be an array of 3 numbers (got {} elements)", value_->size())
                            : fmt::format("must be an array of 3 numbers (got {})", typeName(*value_)));
  return {(*this)[0].number(), (*this)[1].number(), (*this)[2].number()};
}

glm::dvec3 JsonNode::vec3AtLeast(double bound) const {
  const glm::dvec3 v = vec3();
  for (std::size_t i = 0; i < 3; ++i) (*this)[i].numberAtLeast(bound);
  return v;
}

glm::dvec3 JsonNode::direction() const {
  const glm::dvec3 v = vec3();
  if (v == glm::dvec3(0)) fail("must not be [0, 0, 0]: a direction needs a non-zero component");
  return unitVector(v);
}

std::string JsonNode::choice(std::initializer_list<std::string_view> options) const {
  return choice(std::vector<std::string>(options.begin(), options.end()));
}

std::string JsonNode::choice(const std::vector<std::string>& options) const {
  const std::string s = string();
  if (std::find(options.begin(), options.end(), s) != options.end()) return s;
  fail(fmt::format("must be one of {} (got \"{}\")", fmt::join(options, ", "), s));
}

}  // namespace valo::scene
