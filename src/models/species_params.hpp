#pragma once
// Each archetype's branching parameters and textures: the parameter sets of
// the Mediterranean species we draw (docs/scene.md lists them).
#include "models/plant_models.hpp"
#include "models/plant_textures.hpp"
#include "models/weber_penn.hpp"

namespace macchia::models {

struct SpeciesLook {
  TreeParams tree;
  TextureStyle texture;
};

// Every archetype but Rock.
SpeciesLook speciesLook(Archetype a);

} // namespace macchia::models
