#pragma once
// What the fuzz targets share: the input as a file (the mesh and image paths take files), named
// with the extension its first bytes suggest, so one corpus of real files seeds every format.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

namespace valo::fuzz {

inline std::filesystem::path writeInput(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("valo-fuzz-" + std::to_string(::getpid()) + std::string(extension));
  std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file;
}

inline bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view prefix) {
  return size >= prefix.size() && std::string_view(reinterpret_cast<const char*>(data), prefix.size()) == prefix;
}

}  // namespace valo::fuzz
