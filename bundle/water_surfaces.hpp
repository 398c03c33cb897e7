#pragma once
// The lakes' water surfaces as flat meshes at their levels, from a bundle's
// water_mask.tif: what the renderer and the 3D Tiles export draw (the sea is
// one plane at sea level; each lake is its own).
#include "geo/grid.hpp"

#include <vector>

namespace macchia::bundle {

struct WaterSurface {
  double levelM = 0.0;                          // the water's height, metres
  std::vector<float> xy;                        // triangles, two floats (local x, y) a vertex
  float xMin = 0, yMin = 0, xMax = 0, yMax = 0; // bounds of xy
};

// One surface per lake: its cells and a cell round them (so the water meets
// the terrain rising from the bed), as a quad per run of cells along a row.
// `waterMask` holds 0 land, 1 sea, k + 1 lake k; `levelsM[k]` lake k's level.
std::vector<WaterSurface> lakeSurfaces(const geo::Grid<std::uint16_t>& waterMask,
                                       const std::vector<double>& levelsM);

} // namespace macchia::bundle
