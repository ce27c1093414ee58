#pragma once
// Content addresses for the suite's caches (docs/suite.md, "Reuse"): 128-bit XXH3 digests of
// what a result depends on, written as 32 hex digits. XXH3 is not cryptographic; the caches only
// need inputs that differ to get different keys, which 128 bits give with room to spare.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "app/suite/suite_file.hpp"

struct XXH3_state_s;

namespace valo::suite {

class ContentHash {
 public:
  ContentHash();
  ~ContentHash();
  ContentHash(const ContentHash&) = delete;
  ContentHash& operator=(const ContentHash&) = delete;

  // Each part is added with its length, so ("ab", "c") and ("a", "bc") differ.
  ContentHash& add(std::string_view part);
  ContentHash& add(long long value) { return add(std::to_string(value)); }
  // The file's bytes; throws scene::InputError when it cannot be read.
  ContentHash& addFile(const std::filesystem::path& file);
  std::string hex() const;

 private:
  XXH3_state_s* state_;
};

// The scene file's text and every mesh file its objects name.
std::string sceneContentHash(const std::filesystem::path& sceneFile, const scene::Scene& scene);

}  // namespace valo::suite
