#pragma once
// The `weights` of a texture or a species: one factor per parameter (Eq. 1).
#include "scene/scene.hpp"
#include "scene/scene_table.hpp"
#include "weights/factor.hpp"

#include <string>

namespace macchia::scene {

// Reads `weights = [ {param = ...}, ... ]` (or [[<object>.weights]]) of an
// object table. Class names, cover types and raster names are checked against
// the scene read so far.
weights::WeightSpec readWeights(TomlTable& object, const Scene& s, const std::string& name);

} // namespace macchia::scene
