#include "app/suite/content_hash.hpp"

#include <fstream>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <xxhash.h>

#include "scene/error.hpp"

namespace valo::suite {

ContentHash::ContentHash() : state_(XXH3_createState()) { XXH3_128bits_reset(state_); }

ContentHash::~ContentHash() { XXH3_freeState(state_); }

ContentHash& ContentHash::add(std::string_view part) {
  const std::uint64_t size = part.size();
  XXH3_128bits_update(state_, &size, sizeof size);
  XXH3_128bits_update(state_, part.data(), part.size());
  return *this;
}

ContentHash& ContentHash::addFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw scene::InputError(fmt::format("{}: cannot be read", file.string()));
  std::vector<char> buffer(1 << 20);
  std::uint64_t size = 0;
  while (in) {
    in.read(buffer.data(), std::streamsize(buffer.size()));
    XXH3_128bits_update(state_, buffer.data(), std::size_t(in.gcount()));
    size += std::uint64_t(in.gcount());
  }
  XXH3_128bits_update(state_, &size, sizeof size);
  return *this;
}

std::string ContentHash::hex() const {
  const XXH128_hash_t h = XXH3_128bits_digest(state_);
  return fmt::format("{:016x}{:016x}", h.high64, h.low64);
}

std::string sceneContentHash(const std::filesystem::path& sceneFile, const scene::Scene& scene) {
  ContentHash hash;
  hash.addFile(sceneFile);
  for (const scene::Object& object : scene.objects)
    if (const auto* mesh = std::get_if<scene::MeshShape>(&object.shape)) hash.addFile(mesh->resolvedPath);
  return hash.hex();
}

}  // namespace valo::suite
