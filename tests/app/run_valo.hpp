#pragma once
// Runs the valo executable as a user does and captures its exit code and output.
#include <array>
#include <cstdio>
#include <string>

#include <sys/wait.h>

namespace valo::test {

struct Result {
  int code;
  std::string out;  // stdout and stderr together
};

inline Result valo(const std::string& args, const std::string& environment = "") {
  const std::string command =
      environment + " VALO_DATA_PATH=" + VALO_SHARED_MESHES + " " + VALO_EXECUTABLE + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace valo::test
