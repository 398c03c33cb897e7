#pragma once
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

#include <vector>

namespace macchia::geo {

// A closed ring in local metres; the closing segment back to points[0] is implicit.
struct Ring {
  std::vector<LocalXY> points;
  double areaM2() const;  // unsigned
  double lengthM() const; // perimeter
};

struct RegionPolygon {
  Ring outer;
  std::vector<Ring> holes;
};

// The regions where `field` >= `level`, as polygons from GDAL's marching-squares
// contourer on cell centres. Beyond the grid the field is continued below the
// level, mirrored about it, so a region that runs off the grid is closed exactly
// along the grid's outer edge. No cell may equal `level` exactly (nudge first).
std::vector<RegionPolygon> regionsAtOrAbove(const Grid<float>& field, double level);

// Whether a segment a-b lies on the outer edge of the grid (within a micrometre).
bool onGridEdge(const GridSpec& grid, const LocalXY& a, const LocalXY& b);

} // namespace macchia::geo
