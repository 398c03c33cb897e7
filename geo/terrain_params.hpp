#pragma once
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

namespace macchia::geo {

// Per-cell terrain parameters from the metric gradient (Horn's 3x3 weights;
// one-sided at the grid border, so a tilted plane is exact everywhere).
struct TerrainParams {
  Grid<float> slopeDeg;  // 0 = flat, 90 = vertical
  Grid<float> aspectDeg; // direction the slope faces (downhill), clockwise from grid north
                         // (true north after aspectToTrueNorth);
                         // NaN where the cell is exactly flat
};

TerrainParams computeTerrainParams(const Grid<float>& elevationM);

// Turns grid-north aspects into degrees clockwise from true north, [0, 360):
// adds the frame's grid convergence (about 1° across a UTM zone's edge, ~0 near
// an ENU origin). The convergence is smooth, so it is evaluated on a 32-cell
// lattice and interpolated bilinearly (error ≪ 0.001°).
void aspectToTrueNorth(Grid<float>& aspectDeg, const LocalFrame& frame);

} // namespace macchia::geo
