#pragma once
// Outputs checked against the inputs before anything is read or rendered: an output that is an
// input (the same file, by std::filesystem::equivalent, whatever the path's spelling), two
// outputs that are the same file, and an output whose extension does not say what is written
// (`-o x.png` for an EXR) are bad input. Without this, `valo reference v.json -o v.json` replaced
// the scene and `valo compare a.exr b.exr --json a.exr` the reference.

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "scene/error.hpp"
#include "scene/scene.hpp"

namespace valo::app {

struct NamedPath {
  std::string option;  // "-o", "--json", "scene" ...
  std::filesystem::path path;
};

struct OutputFile {
  std::string option;
  std::filesystem::path path;  // "": not asked for
  const char* extension;       // what is written: ".exr", ".png", ".json"
};

// The path as far as it can be resolved: the file when it exists, else its folder's canonical
// path with the name (so "out/../x.exr" and "x.exr" are the same output).
inline std::filesystem::path resolvedPath(const std::filesystem::path& p) {
  std::error_code ec;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  return ec ? p.lexically_normal() : resolved;
}

inline bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return resolvedPath(a) == resolvedPath(b);
}

// The scene file and every mesh file it names.
inline std::vector<NamedPath> sceneInputs(const std::filesystem::path& file, const scene::Scene& s) {
  std::vector<NamedPath> inputs = {{"scene", file}};
  for (const scene::Object& object : s.objects)
    if (const auto* mesh = std::get_if<scene::MeshShape>(&object.shape)) inputs.push_back({"mesh", mesh->resolvedPath});
  return inputs;
}

inline void checkOutputs(const std::vector<NamedPath>& inputs, const std::vector<OutputFile>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const OutputFile& o = outputs[i];
    if (o.path.empty()) continue;
    for (const NamedPath& in : inputs)
      if (!in.path.empty() && sameFile(in.path, o.path))
        throw scene::InputError(fmt::format("{} {}: is the input {} ({}); refusing to overwrite it", o.option,
                                            o.path.string(), in.option, in.path.string()));
    std::string ext = o.path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != o.extension)
      throw scene::InputError(fmt::format("{} {}: writes {}, so the name must end in {} (got \"{}\")", o.option,
                                          o.path.string(), o.extension + 1, o.extension, o.path.extension().string()));
    for (std::size_t j = 0; j < i; ++j)
      if (!outputs[j].path.empty() && sameFile(outputs[j].path, o.path))
        throw scene::InputError(fmt::format("{} {}: is also the output of {}; give each output its own file", o.option,
                                            o.path.string(), outputs[j].option));
  }
}

}  // namespace valo::app
