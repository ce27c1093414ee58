#pragma once
// Running another program: no shell (argv as given, so nothing in a scene or case name is ever
// interpreted), in its own working directory and process group, with extra environment
// variables, its output streams to files, and a timeout after which the whole group is killed
// (a renderer's children with it). The one place valo starts processes.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace valo::suite {

struct ProcessSpec {
  std::vector<std::string> argv;  // argv[0] is looked up on PATH unless it holds a '/'
  std::filesystem::path workingDirectory;
  std::map<std::string, std::string> env;  // over the inherited environment
  double timeoutSeconds = 300;
  std::filesystem::path stdoutFile, stderrFile;
};

struct ProcessResult {
  std::optional<int> exitCode;  // nullopt: it did not exit normally
  int signal = 0;               // the signal that ended it, if one did
  bool timedOut = false;        // killed by valo after timeoutSeconds
  double seconds = 0;           // wall time
};

// Throws std::runtime_error when the program cannot be started (not found, not executable).
ProcessResult runProcess(const ProcessSpec& spec);

// The last `maxLines` lines (at most `maxBytes` bytes) of a text file; "" when it is empty or missing.
std::string fileTail(const std::filesystem::path& file, int maxLines = 20, std::size_t maxBytes = 4000);

// argv as a shell would need it typed, for --explain: each argument quoted where it must be.
std::string shellQuoted(const std::vector<std::string>& argv);

}  // namespace valo::suite
