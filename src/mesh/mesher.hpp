#pragma once
#include "geo/grid.hpp"
#include "mesh/terrain_mesh.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace macchia::mesh {

struct ForcedPoint {
  double x = 0, y = 0, z = 0; // local metres: kept as a vertex (the shoreline)
};

struct MeshSettings {
  double errorBoundM = 1.0; // vertical error bound of LOD 0, metres
  int lods = 4;             // LOD k has bound errorBoundM * 2^k
  double tileM = 512.0;     // tile side, metres
  // The domain meshed, in lattice units of the heightmap's samples: scenes mesh
  // the whole grid extent (half a cell beyond the outer samples, heights
  // clamped); plain heightmaps mesh from the first to the last sample.
  bool pixelIsArea = true;
  // Water over the heightmap's samples (same grid): where `sea` is nonzero,
  // the surface of every LOD stays under seaCeilingM; where `lakeIds` holds
  // k + 1, under lakeCeilingsM[k]. A water sample above its ceiling is meshed
  // at it. Coarse LODs then keep thin land or drop it under the water, never
  // span a triangle over water from one breakwater to the next.
  const geo::Grid<std::uint8_t>* sea = nullptr;
  float seaCeilingM = 0;
  const geo::Grid<std::uint16_t>* lakeIds = nullptr;
  std::vector<float> lakeCeilingsM;
  // A tile of a tiled build (docs/tiling.md): the heights (and water) are a
  // window of the island's grid, offset by whole cells. The lattice, its mesh
  // tiles and their borders are the island's, and only the island's tiles
  // [tileCol0, tileCol0 + tileCols) x [tileRow0, tileRow0 + tileRows) are
  // meshed: their vertices are the island's to the bit, so two tiles share
  // their border vertices. The heights must cover those tiles and a cell
  // more (else std::logic_error). UVs span `uvGrid` (the tile's own maps).
  struct IslandWindow {
    geo::GridSpec island, uvGrid;
    int tileCol0 = 0, tileRow0 = 0, tileCols = 0, tileRows = 0;
  };
  std::optional<IslandWindow> window;
};

// Greedy insertion (Garland & Heckbert): per tile, start from the tile's
// border vertices and the forced points, then insert the DEM sample with the
// largest vertical error until every sample is within the bound; Delaunay
// triangulation by CGAL. Tiles share their border vertices (each tile border is
// simplified once, at LOD 0's bound, and used by every LOD of both tiles), so
// any mix of neighbour LODs is crack-free. LODs are snapshots of the same
// insertion sequence as its error falls below each level's bound. A sample
// the surface covers above its ceiling counts as an error beyond every bound,
// so it is inserted before the coarsest snapshot. Tiles run in parallel.
TerrainMesh buildTerrainMesh(const geo::Grid<float>& heights, const MeshSettings& settings,
                             const std::vector<ForcedPoint>& forced = {});

} // namespace macchia::mesh
