#pragma once
// `valo figures` (docs/figures.md): the thesis' sphere figures regenerated from data/ — the
// triangle sphere (fig. 1), unlit (3), flat without specular (7), Gouraud without specular (9),
// Gouraud with specular at several rotations (10), Phong (12) — each beside the exact reference
// with its error map, and the thesis' qualitative claims measured:
//   - flat shading shows the mesh: luminance steps across triangle edges, error at the edges;
//   - Gouraud suffices for matte surfaces, not for highlights;
//   - Gouraud's highlight changes shape as the sphere turns, Phong's does not;
//   - Blinn-Phong needs a different exponent than Phong for the same highlight (n_B ≈ 4 n_P).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "scene/data_path.hpp"

namespace valo::studies {

// Writes the figures (PNG), figures.json and figures.md into `output`; returns figures.json's
// content: {"figures": [...], "claims": [{"claim", "holds", "criterion", "numbers"}...]}.
nlohmann::json thesisFigures(const std::filesystem::path& dataDir, const scene::DataPath& dataPath,
                             const std::filesystem::path& output);

}  // namespace valo::studies
