#pragma once
#include "geo/grid.hpp"

namespace macchia::geo {

// Per-cell terrain parameters from the metric gradient (Horn's 3x3 weights;
// one-sided at the grid border, so a tilted plane is exact everywhere).
struct TerrainParams {
  Grid<float> slopeDeg;  // 0 = flat, 90 = vertical
  Grid<float> aspectDeg; // direction the slope faces (downhill), clockwise from grid north;
                         // NaN where the cell is exactly flat
};

TerrainParams computeTerrainParams(const Grid<float>& elevationM);

} // namespace macchia::geo
