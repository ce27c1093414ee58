#pragma once
// A compile log for a program holding a user's lighting function (`--shader-lighting`), from a GL
// driver or from glslang (Vulkan), its lines named by the file they are in. The program is
// assembled with #line (realtime/shader_program.hpp) so that the parts are told apart by line.
#include <cctype>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <fmt/format.h>

#include "scene/error.hpp"

namespace valo::realtime {

// Where each part of a program with a user's lighting function starts (GLSL 3.30, 3.4
// "Preprocessor", #line): the user's file at line 1, valo's stage code at kStageLine, the interface
// at kInterfaceLine. The parts are told apart by line, not by source string number, which Mesa
// reports as 0 for semantic errors.
inline constexpr int kStageLine = 100001, kInterfaceLine = 200001;

// A log with each line named by its file: Mesa writes "0:17(5): error: ...", NVIDIA
// "0(17) : error C1008: ...", glslang "ERROR: 0:17: 'x' : ..."; each becomes
// "my_lighting.glsl:17: error: ...", or
// "raster.frag:40: ..." for valo's stage code that calls it. Other lines are kept as they are.
inline std::string shaderLogByFile(const std::string& log, const std::string& userFile, const std::string& stageFile) {
  std::istringstream in(log);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(std::string_view(" \t\r\0", 4)) == std::string::npos) continue;
    // SOURCE, then ':' LINE '(' COLUMN ')' ':' (Mesa), ':' LINE ':' (glslang) or '(' LINE ')' ' : '
    // (NVIDIA).
    std::size_t i = line.find_first_not_of(' ');
    // glslang puts the severity first: "ERROR: 0:17: ..." reads as "...:17: error: ...".
    std::string severity;
    for (const char* s : {"ERROR: ", "WARNING: "})
      if (line.compare(i, std::strlen(s), s) == 0) {
        severity = s[0] == 'E' ? "error: " : "warning: ";
        i += std::strlen(s);
      }
    const auto digits = [&] {
      const std::size_t from = i;
      while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
      return from < i ? std::stoi(line.substr(from, i - from)) : -1;
    };
    const bool source = digits() >= 0;
    int at = -1;
    std::size_t rest = std::string::npos;
    if (source && i < line.size() && line[i] == ':') {  // Mesa
      ++i;
      at = digits();
      if (i < line.size() && line[i] == '(') {
        rest = line.find("):", i);
        if (rest != std::string::npos) rest += 2;
      } else if (i < line.size() && line[i] == ':') {  // glslang
        rest = i + 1;
      }
    } else if (source && i < line.size() && line[i] == '(') {  // NVIDIA
      ++i;
      at = digits();
      if (i < line.size() && line[i] == ')') rest = line.find(':', i);
      if (rest != std::string::npos) rest += 1;
    }
    if (at < 0 || rest == std::string::npos) {
      out += "  " + line + "\n";
      continue;
    }
    const auto [file, number] = at >= kInterfaceLine
                                    ? std::pair{std::string("lighting_interface.glsl"), at - kInterfaceLine + 1}
                                : at >= kStageLine ? std::pair{stageFile, at - kStageLine + 1}
                                                   : std::pair{userFile, at};
    const std::size_t text = line.find_first_not_of(' ', rest);
    out += fmt::format("  {}:{}: {}{}\n", file, number, severity, text == std::string::npos ? "" : line.substr(text));
  }
  return out;
}

// A compile or link error: with valo's own shaders, a bug (std::runtime_error); with a user's
// lighting function, bad input naming their file (exit 2).
[[noreturn]] inline void throwShaderError(const std::string& what, const std::string& log, bool user,
                                          const std::string& userFile, const std::string& stageFile) {
  if (!user) throw std::runtime_error(what + ":\n" + log);
  throw scene::InputError(fmt::format("{}: {} with valo's shaders (docs/external-renderers.md, \"User GLSL\"):\n{}",
                                      userFile, what, shaderLogByFile(log, userFile, stageFile)));
}

}  // namespace valo::realtime
