#pragma once
// What the fuzz targets share: the input as a file (the mesh and image paths take files), named
// with the extension its first bytes suggest, so one corpus of real files seeds every format.
#include <unistd.h>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace valo::fuzz {

// The input as a file of this process's own, removed when the input has been tried.
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size, std::string_view extension)
      : path_(std::filesystem::temp_directory_path() /
              ("valo-fuzz-" + std::to_string(::getpid()) + std::string(extension))) {
    std::ofstream(path_, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view prefix) {
  return size >= prefix.size() && std::string_view(reinterpret_cast<const char*>(data), prefix.size()) == prefix;
}

}  // namespace valo::fuzz
