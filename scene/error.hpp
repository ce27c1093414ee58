#pragma once
// Errors that leave valo with a documented exit code (docs/design.md, "Command line").

#include <filesystem>
#include <stdexcept>
#include <string>

namespace valo::scene {

// Bad input from the user (a scene, mesh, image or option): exit code 2. The message is one
// line that names the file (and the key path or term) and says what is wrong.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Why `file` cannot be read as an input file: "" when it is a regular file (or a link to one),
// else "no such file", "is a directory, not a file", "is a FIFO (named pipe), not a file" ...,
// so that a user who gave a folder is not told it does not exist.
inline std::string notAFile(const std::filesystem::path& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  switch (status.type()) {
    case fs::file_type::regular:
      return "";
    case fs::file_type::directory:
      return "is a directory, not a file";
    case fs::file_type::fifo:
      return "is a FIFO (named pipe), not a file";
    case fs::file_type::socket:
      return "is a socket, not a file";
    case fs::file_type::block:
    case fs::file_type::character:
      return "is a device, not a file";
    case fs::file_type::not_found:
      return "no such file";
    default:
      return ec ? "cannot be examined: " + ec.message() : "is not a regular file";
  }
}

}  // namespace valo::scene
