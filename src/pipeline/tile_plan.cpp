#include "pipeline/tile_plan.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia {

TileGrid planTileGrid(const geo::GridSpec& island, double regionM, double meshTileM, double tileKm,
                      const TileHalo& halo) {
  if (!(tileKm >= 0.5 && tileKm <= 1000))
    throw InputError("plan --tile-km: expected a tile side in 0.5..1000 km");
  if (!(regionM > 0) || !(meshTileM >= regionM))
    throw InputError("plan: mesh.tile_m must be a whole multiple of scatter.region_m");
  const int meshRegions = std::max(1, int(std::lround(meshTileM / regionM)));
  TileGrid g;
  g.regionM = regionM;
  g.meshTileM = meshTileM;
  g.halo = halo;
  g.islandCols = std::max(1, int(std::ceil(island.widthM() / regionM - 1e-9)));
  g.islandRows = std::max(1, int(std::ceil(island.heightM() / regionM - 1e-9)));
  const int meshTiles = std::max(1, int(std::lround(tileKm * 1000.0 / meshTileM)));
  g.tileRegions = meshTiles * meshRegions;
  g.cols = (g.islandCols + g.tileRegions - 1) / g.tileRegions;
  g.rows = (g.islandRows + g.tileRegions - 1) / g.tileRegions;
  const int idDigits = std::max(2, int(std::to_string(std::max(g.cols, g.rows) - 1).size()));
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      PlannedTile t;
      t.col = c;
      t.row = r;
      // Zero-padded to the grid's widest index, so that the ids sort as the grid.
      auto padded = [&](int v) {
        const std::string d = std::to_string(v);
        return std::string(std::size_t(idDigits) - std::min(d.size(), std::size_t(idDigits)), '0') +
               d;
      };
      t.id = "t" + padded(r) + "_" + padded(c);
      t.core.col0 = c * g.tileRegions;
      t.core.row0 = r * g.tileRegions;
      t.core.cols = std::min(g.tileRegions, g.islandCols - t.core.col0);
      t.core.rows = std::min(g.tileRegions, g.islandRows - t.core.row0);
      t.halo.col0 = std::max(0, t.core.col0 - halo.cols);
      t.halo.row0 = std::max(0, t.core.row0 - halo.rows);
      t.halo.cols = std::min(g.islandCols, t.core.col0 + t.core.cols + halo.cols) - t.halo.col0;
      t.halo.rows = std::min(g.islandRows, t.core.row0 + t.core.rows + halo.rows) - t.halo.row0;
      g.tiles.push_back(t);
    }
  return g;
}

WindowM windowMetres(const geo::GridSpec& island, double regionM, const RegionWindow& w) {
  WindowM m;
  m.x0 = std::max(island.xMinM, island.xMinM + w.col0 * regionM);
  m.x1 = std::min(island.xMaxM(), island.xMinM + (w.col0 + w.cols) * regionM);
  m.y1 = std::min(island.yMaxM, island.yMaxM - w.row0 * regionM);
  m.y0 = std::max(island.yMinM(), island.yMaxM - (w.row0 + w.rows) * regionM);
  return m;
}

} // namespace macchia
