#pragma once
// Plant and rock models, in the core (the renderer and the glTF export both
// use them): plants grown as branching skeletons with leaf cards after Weber &
// Penn (models/weber_penn.hpp), rocks as rough polyhedra. Metres, z up, the
// base at the origin, sized for the species' mean height and crown; instances
// scale them.
#include "io/image_file.hpp"
#include "scatter/plants.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::models {

// Aleppo pine, holm oak, olive, strawberry tree, a generic maquis shrub, rock,
// Italian cypress, mastic, myrtle and a low garrigue shrub (models/species_params.cpp).
enum class Archetype { Pine, Oak, Olive, Arbutus, Shrub, Rock, Cypress, Mastic, Myrtle, Garrigue };
inline constexpr int kArchetypes = 10;

// From the scene's `model` key, else from the species' name and kind.
Archetype archetypeOf(const std::string& model, const scatter::SpeciesDef& s);
const char* archetypeName(Archetype a);
bool archetypeFromName(const std::string& name, Archetype& out);

// What a vertex samples: nothing (its colour alone), the species' bark or its
// leaf-card texture (alpha cut out). A triangle's vertices share one.
enum class Material : std::uint8_t { Plain = 0, Bark = 1, Leaves = 2 };

struct PlantMesh {
  std::vector<std::array<float, 3>> positions, normals;
  // sRGB vertex colours: the colour of plain vertices, a multiplier of the
  // texture for the others (shading baked in: darker inside the crown).
  std::vector<std::array<std::uint8_t, 3>> colours;
  std::vector<std::array<float, 2>> uvs; // texture v runs down the image (row 0 at v = 0)
  std::vector<Material> materials;
  std::vector<std::uint32_t> indices; // counter-clockwise from outside
  std::size_t triangles() const { return indices.size() / 3; }
};

struct PlantModel {
  std::string species;
  Archetype archetype = Archetype::Shrub;
  double heightM = 1.0, radiusM = 1.0; // the size the meshes are made at
  std::vector<PlantMesh> lods;         // finest first; at least 3
};

// The seed a species' model and grass texture are made from: its name, so the
// renderer and the exports draw the same plant.
std::uint64_t modelSeed(const std::string& speciesName);

// Deterministic for a seed: the same species and variant always look the same;
// another variant is another plant of the species (kVariants are drawn).
PlantModel makePlantModel(const scatter::SpeciesDef& species, Archetype archetype,
                          std::uint64_t seed, int variant = 0);
inline constexpr int kVariants = 4;
// A plant's variant from its rotation byte (0..255), so the renderer (which
// reads plants.bin) and the exports (which hold the plants) pick the same one.
inline int variantOf(int rotationByte) {
  return ((rotationByte % 256) + 256) % 256 % kVariants;
}
// The same from a rotation in degrees (plants.bin).
inline int variantOfDeg(double rotationDeg) {
  return variantOf(int(std::lround(rotationDeg * 256.0 / 360.0)));
}
// The instance scale (up) and width (across, relative to the scale) of a plant
// of `heightM` and crown `crownM` drawn with a model made at `modelHeightM`
// and `modelCrownM`: what the renderer and the exports both draw.
inline std::array<float, 2> instanceScale(double heightM, double crownM, double modelHeightM,
                                          double modelCrownM) {
  const double scale = std::max(0.05, heightM / modelHeightM);
  const double wide = crownM > 0 ? std::clamp(crownM / modelCrownM / scale, 0.25, 4.0) : 1.0;
  return {float(scale), float(wide)};
}

// A species' bark and leaf-card textures (RGBA, 128 x 128, sRGB; leaves cut
// out by alpha). Rocks and plain vertices use none.
struct PlantTextures {
  io::Image8 bark, leaves;
};
PlantTextures makePlantTextures(Archetype archetype, std::uint64_t seed);

// The model's outline seen from above at a crown radius of 1: the convex hull
// of its finest mesh, counter-clockwise (the canopy cover is measured with it).
std::vector<std::array<float, 2>> crownOutline(const PlantModel& model);

// A grass billboard texture (RGBA, alpha cutout) drawn for a grass species:
// blades, stalks and flower heads in its colours.
io::Image8 makeGrassTexture(const scatter::SpeciesDef& species, std::uint64_t seed, int width = 64,
                            int height = 128);

} // namespace macchia::models
