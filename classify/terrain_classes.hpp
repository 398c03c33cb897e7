#pragma once
// Classes from the terrain alone, for a place with no image and no land-cover
// map: a Mediterranean zonation by slope, aspect and height (docs/scene.md
// [classify.terrain]) so that a DEM-only scene grows grass on the flats,
// maquis on the gentle slopes, woodland on the steep and the shaded ones and
// nothing on cliffs, instead of every species everywhere.
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::classify {

struct TerrainClassRules {
  int flat = -1, gentle = -1, steep = -1, cliff = -1, high = -1, summit = -1; // class indices
  double gentleDeg = 5, steepDeg = 15, cliffDeg = 40;
  double woodlandAboveM = 150;  // lower steep ground is maquis (the woodland is long cut there)
  double shadedWoodlandDeg = 8; // north-facing slopes this steep above woodlandAboveM: woodland
  double treelineM = 1500, bareAboveM = 2000;
  double landAboveM = 5.0; // copy of sea.coast_height_m: below it no class (PIPELINE.md §3)
};

// kNoClass where the height is NaN or at most landAboveM, or a rule's class is -1.
geo::Grid<std::uint8_t> terrainClassMap(const geo::Grid<float>& heightM,
                                        const geo::Grid<float>& slopeDeg,
                                        const geo::Grid<float>& aspectDeg,
                                        const TerrainClassRules& rules);

} // namespace macchia::classify
