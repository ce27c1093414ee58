#pragma once
// `valo figures` (docs/figures.md): the thesis' sphere figures regenerated from data/ — the
// triangle sphere (fig. 1), unlit (3), flat without specular (7), Gouraud without specular (9),
// Gouraud with specular at several rotations (10), Phong (12) — each beside the exact reference
// with its error map, and the thesis' qualitative claims measured:
//   - flat shading shows the mesh: luminance steps across triangle edges, error at the edges;
//   - Gouraud suffices for matte surfaces, not for highlights;
//   - Gouraud's highlight changes shape as the sphere turns, Phong's does not (its moments);
//   - under Phong shading the mesh is seen only in its polygonal outline;
//   - Blinn-Phong needs a different exponent than Phong for the same highlight (n_B ≈ 4 n_P);
//   - the cost claims (thesis_costs.hpp) and the hybrid, as verdicts from timings;
// and what each of the thesis' literal definitions (scene/variants.hpp) costs against exact.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/studies/claim.hpp"
#include "scene/data_path.hpp"

namespace valo::studies {

// One figure: the technique's image and its strip beside the exact reference (PNG files in the
// output folder), with its error against the reference.
struct Figure {
  int number = 0;  // the thesis' figure number
  std::string title, image, strip;
  double interiorRmse = 0, interiorMax = 0, flipMean = 0;
  std::size_t silhouettePixels = 0;
};

// What one of the thesis' literal definitions (scene/variants.hpp) costs one technique: its
// interior RMSE against the exact surface with valo's definition and with the thesis'.
struct DefinitionCost {
  std::string variant, value, technique;
  double valoRmse = 0, thesisRmse = 0;
};

struct ThesisFigures {
  std::vector<Figure> figures;
  std::vector<Claim> claims;
  std::vector<DefinitionCost> definitions;
  std::string command;        // the `valo figures` command line that reproduces every number
  nlohmann::json vectors;     // the lighting vectors drawn in vectors.png (vector_diagram.hpp)
  nlohmann::json scenes;      // what the claims were measured on, and how it was derived
  std::size_t triangles = 0;  // of the specular scene the claims are measured on

  bool allHold() const;
};

// figures.json (schema "valo.figures/1").
nlohmann::json toJson(const ThesisFigures& result);

struct FiguresOptions {
  std::string backend = "soft";  // what draws every realtime image (app/realtime_backend.hpp)
  int rounds = 15;               // frames per technique in a cost claim's alternated runs
  int tessellation = 0;          // > 0: every analytic shape with this many segments (`--tessellation`)
  int width = 0, height = 0;     // > 0: every image this size, the field of view kept (`--size`)
  std::filesystem::path scene;   // non-empty: every claim on this scene (`--scene`; claim_scenes.hpp)
};

// Writes the figures (PNG), figures.json and figures.md into `output`.
ThesisFigures thesisFigures(const std::filesystem::path& dataDir, const scene::DataPath& dataPath,
                            const std::filesystem::path& output, const FiguresOptions& options = {});

}  // namespace valo::studies
