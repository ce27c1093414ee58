#pragma once
// Scene files (docs/design.md, "Scene files"; every key in docs/scene-format.md): parsed with
// nlohmann-json and validated fully at load, meshes imported and resolved through the data path.

#include <filesystem>
#include <string>

#include "scene/data_path.hpp"
#include "scene/scene.hpp"

namespace valo::scene {

// Throws InputError, naming the file, line and key path, for anything wrong in the file or in a
// mesh it names.
Scene loadScene(const std::filesystem::path& file, const DataPath& dataPath = DataPath::fromEnvironment());

// The same from text; `file` is used in messages and its folder to resolve mesh paths.
Scene parseScene(std::string text, const std::filesystem::path& file, const DataPath& dataPath);

}  // namespace valo::scene
