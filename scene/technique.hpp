#pragma once
// An object's own shading technique: the scene file's per-object `"shading"` key, which
// `--shading scene` (rasterizers) and `--surface scene` (reference) honour. It is what the thesis
// proposes for a scene of several materials: Gouraud for the matte objects, whose diffuse term
// varies slowly enough for the vertices to sample it, Phong for the specular ones, whose highlight
// the vertices miss (docs/figures.md, "The hybrid").

#include "scene/enum_names.hpp"

namespace valo::scene {

enum class Technique { Flat, Gouraud, Phong };

inline constexpr EnumNames<Technique, 3> kObjectShadingNames{
    {{Technique::Flat, "flat"}, {Technique::Gouraud, "gouraud"}, {Technique::Phong, "phong"}}};

// An object without the key is drawn with Phong shading, valo's default technique.
inline constexpr Technique kDefaultTechnique = Technique::Phong;

}  // namespace valo::scene
