#include "stages/meshing.hpp"

#include "mesh/mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace macchia {

geo::Grid<float> meshedHeights(const Georeferenced& geo, const classify::Coast& coast,
                               double seaLevelM) {
  geo::Grid<float> z = geo.elevationM;
  for (std::size_t i = 0; i < z.values().size(); ++i) {
    if (coast.sea.values()[i])
      z.values()[i] = std::min(z.values()[i], float(seaLevelM - kWaterClearanceM));
    else if (!coast.lakeIds.empty() && coast.lakeIds.values()[i])
      z.values()[i] =
          std::min(z.values()[i],
                   float(coast.lakes[coast.lakeIds.values()[i] - 1u].levelM - kWaterClearanceM));
  }
  return z;
}

// A tile of a few cells is all overhead (a coarse DEM under the default 1 km
// tile gave a million glTF meshes): tiles hold at least 16 cells a side, a
// whole multiple of tile_m so they stay on the scatter regions.
double meshTileM(const MeshOptions& options, double cellM) {
  return options.tileM * std::max(1.0, std::ceil(16.0 * cellM / options.tileM));
}

Meshing meshTerrain(const MeshOptions& options, const Georeferenced& geo,
                    const classify::Coast& coast,
                    const std::optional<mesh::MeshSettings::IslandWindow>& window) {
  const auto t0 = std::chrono::steady_clock::now();
  mesh::MeshSettings s;
  s.errorBoundM = options.errorM;
  s.lods = options.lods;
  s.tileM = meshTileM(options, geo.elevationM.spec().cellM);
  s.pixelIsArea = true;
  s.window = window;
  // The shoreline's vertices, at sea level: sea meets land where the coast is.
  std::vector<mesh::ForcedPoint> forced;
  if (options.keepShoreline) {
    // The coast runs along the island's edge are no shore (a tile's edge cuts none).
    const geo::GridSpec& g = window ? window->island : geo.elevationM.spec();
    for (const geo::RegionPolygon& p : coast.land) {
      for (const auto& part : classify::coastParts(p.outer, g))
        for (const geo::LocalXY& q : part)
          forced.push_back({q.x, q.y, options.seaLevelM});
      for (const geo::Ring& h : p.holes)
        for (const geo::LocalXY& q : h.points)
          forced.push_back({q.x, q.y, options.seaLevelM});
    }
    // Each lake's shore, at its level.
    for (const classify::LakeShore& l : coast.lakes)
      for (const geo::RegionPolygon& p : l.water) {
        for (const geo::LocalXY& q : p.outer.points)
          forced.push_back({q.x, q.y, l.levelM});
        for (const geo::Ring& h : p.holes)
          for (const geo::LocalXY& q : h.points)
            forced.push_back({q.x, q.y, l.levelM});
      }
    // A coast run can repeat its first point at the end.
    std::sort(forced.begin(), forced.end(),
              [](const auto& a, const auto& b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
    forced.erase(std::unique(forced.begin(), forced.end(),
                             [](const auto& a, const auto& b) {
                               return std::abs(a.x - b.x) < 1e-6 && std::abs(a.y - b.y) < 1e-6;
                             }),
                 forced.end());
  }
  // Water samples: every LOD stays under the water there (kWaterClearanceM),
  // so that far away a port's basins never turn to land; a water cell above
  // its water (an islet under sea.min_area_m2 merged into the sea) is meshed
  // under it, not left afloat.
  s.sea = &coast.sea;
  s.seaCeilingM = float(options.seaLevelM - kWaterClearanceM);
  if (!coast.lakeIds.empty()) {
    s.lakeIds = &coast.lakeIds;
    for (const classify::LakeShore& l : coast.lakes)
      s.lakeCeilingsM.push_back(float(l.levelM - kWaterClearanceM));
  }
  Meshing out;
  out.mesh = mesh::buildTerrainMesh(geo.elevationM, s, forced);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

std::unique_ptr<geo::MeshSurface> drawnSurface(const Georeferenced& geo, const Meshing& m,
                                               const classify::Coast& coast, double seaLevelM) {
  auto s = std::make_unique<geo::MeshSurface>(geo.elevationM, seaLevelM, &coast.distanceToShoreM);
  for (const mesh::Tile& t : m.mesh.tiles)
    if (!t.lods.empty())
      s->addTriangles(t.lods[0].positions.front().data(), 3, t.lods[0].positions.size(),
                      t.lods[0].indices.data(), t.lods[0].indices.size());
  s->finish();
  return s;
}

} // namespace macchia
