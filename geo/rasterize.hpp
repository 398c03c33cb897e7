#pragma once
// Polygons burnt into a grid (GDAL's rasterizer): a cell takes the value of
// the last polygon, in the order given, whose area holds its centre.
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

#include <cstdint>
#include <vector>

namespace macchia::geo {

using LocalRing = std::vector<LocalXY>;
struct LocalPolygon {
  std::vector<LocalRing> rings; // outer, then holes
  float value = 0.0f;
};

// `fill` where no polygon holds a cell's centre.
Grid<float> rasterizePolygons(const GridSpec& grid, const std::vector<LocalPolygon>& polygons,
                              float fill);

// 1 on every cell a polyline passes through (GDAL's ALL_TOUCHED): a barrier
// no 4-connected walk crosses.
Grid<std::uint8_t> rasterizeLines(const GridSpec& grid,
                                  const std::vector<std::vector<LocalXY>>& lines);

// A polygon's area in m² (outer ring less its holes).
double polygonAreaM2(const LocalPolygon& p);

} // namespace macchia::geo
