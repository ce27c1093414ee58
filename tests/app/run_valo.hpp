#pragma once
// Runs the valo executable (and the other programs the app tests need) as a user does, and
// captures the exit code and output.
#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "tests/scratch.hpp"

namespace valo::test {

struct Result {
  int code;
  std::string out;  // what the command printed (stdout; stderr too where the command says 2>&1)
};

inline Result run(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 65536> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// A file's bytes ("" when it cannot be read).
inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A JSON file valo wrote, parsed.
inline nlohmann::json readJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

// valo with `args`, stdout and stderr together, and `environment` (NAME=VALUE ...). Without the
// CI systems' own variables: a test run under GitHub Actions or GitLab CI must not print their
// annotations or write into the job's step summary (docs/gating.md) unless it sets them itself.
inline Result valo(const std::string& args, const std::string& environment = "") {
  return run("env -u GITHUB_ACTIONS -u GITHUB_STEP_SUMMARY -u GITLAB_CI " + environment +
             " VALO_DATA_PATH=" + VALO_SHARED_MESHES + " " + VALO_EXECUTABLE + " " + args + " 2>&1");
}

// tests/app/validate_results.py on OUT/results.json (against docs/results.schema.json) and
// OUT/junit.xml: exit 0 and a JSON summary of what it read, or the schema's complaint.
// `junit` false: results.json alone (a checkpoint has no junit.xml yet).
inline Result validateResults(const std::filesystem::path& out, bool junit = true) {
  const auto quoted = [](const std::filesystem::path& p) {
    std::string q = "'";
    for (char ch : p.string()) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
  };
  return run(std::string("/usr/bin/python3 ") + VALO_SOURCE_DIR + "/tests/app/validate_results.py " + VALO_SOURCE_DIR +
             "/docs/results.schema.json " + quoted(out / "results.json") + " " +
             (junit ? quoted(out / "junit.xml") : std::string("-")) + " 2>&1");
}

// An attribute of the first element in `html` that has it ("" when none), with the entities a
// DOM dump writes in attribute values decoded: the JSON the pages record on <html>.
inline std::string htmlAttribute(const std::string& html, const std::string& name) {
  const std::string open = " " + name + "=\"";
  const auto at = html.find(open);
  if (at == std::string::npos) return "";
  const auto begin = at + open.size();
  std::string v = html.substr(begin, html.find('"', begin) - begin);
  for (const auto& [from, to] :
       {std::pair<const char*, const char*>{"&quot;", "\""}, {"&lt;", "<"}, {"&gt;", ">"}, {"&amp;", "&"}})
    for (std::size_t p = 0; (p = v.find(from, p)) != std::string::npos; p += std::string(to).size())
      v.replace(p, std::string(from).size(), to);
  return v;
}

// The DOM of a page opened from disk in Debian's headless Chromium once its scripts and timers
// have run (virtual time), with the flags a sandboxed, offline machine needs. Chromium's log,
// which holds the page's console messages, goes to `log`.
inline Result chromiumDom(const std::filesystem::path& page, const std::filesystem::path& profile,
                          const std::filesystem::path& log) {
  return run(
      "/usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir=" +
      profile.string() + " --enable-logging=stderr --v=0 --virtual-time-budget=10000 --dump-dom file://" +
      std::filesystem::absolute(page).string() + " 2>" + log.string());
}

}  // namespace valo::test
