#pragma once
// Reading a JSON input file with validation at the boundary (CONTRIBUTING.md, "Code style" 5): every error names the
// file, the line (found by re-scanning the text only when an error is reported) and the key path,
// e.g. `x.json:14: objects[2].material.shininess: must be > 0 (got -3)`.

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "scene/enum_names.hpp"

namespace valo::scene {

// One step of a key path: an object member or an array element.
struct PathStep {
  std::string key;        // member name, or "" for an element
  std::size_t index = 0;  // element index
};

class JsonNode;

class JsonDocument : public std::enable_shared_from_this<JsonDocument> {
 public:
  // Throws InputError: the file cannot be read, or is not JSON (with line and column).
  static std::shared_ptr<const JsonDocument> load(const std::filesystem::path& file);
  static std::shared_ptr<const JsonDocument> parse(std::string text, std::filesystem::path file);

  const std::filesystem::path& file() const { return file_; }
  // The 1-based line where the member or element at `path` starts; 0 when it cannot be found.
  int lineOf(const std::vector<PathStep>& path) const;

  JsonNode root() const;

 private:
  std::filesystem::path file_;
  std::string text_;
  nlohmann::json root_;
};

class JsonNode {
 public:
  JsonNode(std::shared_ptr<const JsonDocument> doc, const nlohmann::json* value, std::vector<PathStep> path)
      : doc_(std::move(doc)), value_(value), path_(std::move(path)) {}

  const nlohmann::json& json() const { return *value_; }
  const JsonDocument& document() const { return *doc_; }
  std::string path() const;  // "objects[2].material.shininess"

  // Members of an object. `at` requires the member; `find` returns nullopt when it is absent.
  // expectObject fails on any member not in `allowed`, naming it.
  void expectObject(std::initializer_list<std::string_view> allowed) const;
  JsonNode at(std::string_view key) const;
  std::vector<std::string> keys() const;  // the member names of an object
  std::optional<JsonNode> find(std::string_view key) const;
  bool has(std::string_view key) const { return value_->is_object() && value_->contains(key); }

  // Elements of an array.
  std::size_t expectArray() const;
  JsonNode operator[](std::size_t index) const;

  // Typed values; each fails with the expected and the actual type or value.
  double number() const;  // finite
  double numberAbove(double bound) const;
  double numberAtLeast(double bound) const;
  int integer(int min, int max) const;
  std::uint64_t count() const;  // an integer ≥ 0 (a count or size in a file valo wrote)
  std::string string() const;
  bool boolean() const;
  glm::dvec3 vec3() const;  // [x, y, z], finite
  glm::dvec3 vec3AtLeast(double bound) const;
  glm::dvec3 direction() const;  // a vec3 other than [0, 0, 0], as a unit vector (unit_vector.hpp)
  std::string choice(std::initializer_list<std::string_view> options) const;
  std::string choice(const std::vector<std::string>& options) const;
  template <class E, std::size_t N>
  E choice(const EnumNames<E, N>& names) const {  // one of an enum's names (enum_names.hpp)
    return *valueOf(names, choice(allNames(names)));
  }

  [[noreturn]] void fail(std::string_view message) const;

 private:
  std::shared_ptr<const JsonDocument> doc_;
  const nlohmann::json* value_;
  std::vector<PathStep> path_;
};

// "%g"-style number for messages: 0.1, -3, 1e+20, nan, inf.
std::string formatNumber(double x);

}  // namespace valo::scene
