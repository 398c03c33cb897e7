#pragma once
// The tile grid of a tiled build (issue 38, docs/tiling.md): square tiles of
// whole mesh tiles (so whole scatter regions), from the island's north-west
// corner, each with a halo of regions the scatter's passes need around its
// core. Pure: the grids in, the tiles out.
#include "geo/grid.hpp"

#include <string>
#include <vector>

namespace macchia {

// How far beyond its core the streets that clear a tile's cover and town
// reach (they are clipped to the core for drawing): more than half the widest
// street (16 lanes) with the widest crown, and the reach of a generated
// building across the core's edge.
constexpr double kTileRoadReachM = 100.0;

// A window of the island's scatter regions: [col0, col0 + cols) x [row0, row0 + rows).
struct RegionWindow {
  int col0 = 0, row0 = 0, cols = 0, rows = 0;
  bool operator==(const RegionWindow&) const = default;
};

// The halo a tile's core needs, in regions (docs/tiling.md): the collision
// scatter's four passes reach 3 regions east and west and 1 north and south
// (derived); the survival run, measured, 3 and 2 on the test island; the grass
// none. The default doubles the survival's measure.
struct TileHalo {
  int cols = 6, rows = 3;
};

struct PlannedTile {
  std::string id; // "t<row>_<col>", zero-padded: sorts as the grid
  int col = 0, row = 0;
  RegionWindow core, halo; // the halo window holds the core, clipped to the island
};

struct TileGrid {
  double regionM = 0, meshTileM = 0;
  int islandCols = 0, islandRows = 0; // the island's regions
  int tileRegions = 0;                // a tile's side, in regions (whole mesh tiles)
  int cols = 0, rows = 0;             // tiles
  TileHalo halo;
  std::vector<PlannedTile> tiles; // row-major
};

// Tiles of about `tileKm` a side over `island` (the DEM grid), rounded to whole
// mesh tiles of `meshTileM` (a whole multiple of `regionM`). Throws
// InputError for a tile size outside 0.5..1000 km.
TileGrid planTileGrid(const geo::GridSpec& island, double regionM, double meshTileM, double tileKm,
                      const TileHalo& halo = {});

// A window's extent in the frame's metres, clipped to the island: x0, y0, x1, y1.
struct WindowM {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
WindowM windowMetres(const geo::GridSpec& island, double regionM, const RegionWindow& w);

} // namespace macchia
