#pragma once
// Procedural low-poly plant and rock models, in the core (the renderer and the
// glTF export both use them). Metres, z up, the base at the origin, sized for
// the species' mean height; instances scale them.
#include "io/image_file.hpp"
#include "scatter/plants.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::models {

enum class Archetype { Pine, Oak, Olive, Arbutus, Shrub, Rock };

// From the scene's `model` key, else from the species' name and kind.
Archetype archetypeOf(const std::string& model, const scatter::SpeciesDef& s);
const char* archetypeName(Archetype a);
bool archetypeFromName(const std::string& name, Archetype& out);

struct PlantMesh {
  std::vector<std::array<float, 3>> positions, normals;
  std::vector<std::array<std::uint8_t, 3>> colours; // sRGB vertex colours
  std::vector<std::uint32_t> indices;               // counter-clockwise from outside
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

// Deterministic for a seed: the same species always looks the same.
PlantModel makePlantModel(const scatter::SpeciesDef& species, Archetype archetype,
                          std::uint64_t seed);

// The model's outline seen from above at a crown radius of 1: the convex hull
// of its finest mesh, counter-clockwise (the canopy cover is measured with it).
std::vector<std::array<float, 2>> crownOutline(const PlantModel& model);

// A grass billboard texture (RGBA, alpha cutout) drawn for a grass species:
// blades, stalks and flower heads in its colours.
io::Image8 makeGrassTexture(const scatter::SpeciesDef& species, std::uint64_t seed, int width = 64,
                            int height = 128);

} // namespace macchia::models
