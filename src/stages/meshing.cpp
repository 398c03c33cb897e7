#include "stages/meshing.hpp"

#include "mesh/mesher.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace macchia {

geo::Grid<float> waterCeiling(const classify::Coast& coast, double seaLevelM) {
  geo::Grid<float> ceiling(coast.sea.spec(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < ceiling.values().size(); ++i) {
    double level = NAN;
    if (coast.sea.values()[i])
      level = seaLevelM;
    else if (!coast.lakeIds.empty() && coast.lakeIds.values()[i])
      level = coast.lakes[coast.lakeIds.values()[i] - 1u].levelM;
    if (!std::isnan(level)) ceiling.values()[i] = float(level - kWaterClearanceM);
  }
  return ceiling;
}

geo::Grid<float> meshedHeights(const Georeferenced& geo, const classify::Coast& coast,
                               double seaLevelM) {
  geo::Grid<float> z = geo.elevationM;
  const geo::Grid<float> ceiling = waterCeiling(coast, seaLevelM);
  for (std::size_t i = 0; i < z.values().size(); ++i)
    z.values()[i] = std::min(z.values()[i], ceiling.values()[i]);
  return z;
}

Meshing meshTerrain(const MeshOptions& options, const Georeferenced& geo,
                    const classify::Coast& coast) {
  const auto t0 = std::chrono::steady_clock::now();
  mesh::MeshSettings s;
  s.errorBoundM = options.errorM;
  s.lods = options.lods;
  // A tile of a few cells is all overhead (a coarse DEM under the default
  // 1 km tile gave a million glTF meshes): tiles hold at least 16 cells a
  // side, a whole multiple of tile_m so they stay on the scatter regions.
  const double cellM = geo.elevationM.spec().cellM;
  s.tileM = options.tileM * std::max(1.0, std::ceil(16.0 * cellM / options.tileM));
  s.pixelIsArea = true;
  // The shoreline's vertices, at sea level: sea meets land where the coast is.
  std::vector<mesh::ForcedPoint> forced;
  if (options.keepShoreline) {
    const geo::GridSpec& g = geo.elevationM.spec();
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
  // so that far away a port's basins never turn to land.
  const geo::Grid<float> ceiling = waterCeiling(coast, options.seaLevelM);
  bool anyWater = false, above = false;
  for (std::size_t i = 0; i < ceiling.values().size(); ++i)
    if (std::isfinite(ceiling.values()[i])) {
      anyWater = true;
      above = above || geo.elevationM.values()[i] > ceiling.values()[i];
    }
  if (anyWater) s.ceilingM = &ceiling;
  // Water cells standing above their water (islets under sea.min_area_m2
  // merged into the sea) are drawn under it too, not as land afloat.
  std::optional<geo::Grid<float>> clamped;
  if (above) clamped = meshedHeights(geo, coast, options.seaLevelM);
  Meshing out;
  out.mesh = mesh::buildTerrainMesh(clamped ? *clamped : geo.elevationM, s, forced);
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
