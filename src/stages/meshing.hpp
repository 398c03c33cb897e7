#pragma once
// Stage 6: the terrain mesh (PIPELINE.md §7).
#include "classify/coast.hpp"
#include "geo/terrain_surface.hpp"
#include "mesh/mesher.hpp"
#include "mesh/terrain_mesh.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <memory>

namespace macchia {

struct Meshing {
  mesh::TerrainMesh mesh;
  double seconds = 0;
};

// The surface the renderer draws (LOD 0 of the tiles), with the shore distance
// as its sea test: exports place cover on it.
std::unique_ptr<geo::MeshSurface> drawnSurface(const Georeferenced& geo, const Meshing& m,
                                               const classify::Coast& coast, double seaLevelM);

// Every LOD of the terrain stays this far under the water's surface over
// water cells (sea and lakes): thin land is kept or drops under the water.
constexpr double kWaterClearanceM = 0.1;

// The heights the mesher meshes (and its errors are measured against): the
// DEM, with water cells no higher than kWaterClearanceM under their water (an
// islet under sea.min_area_m2 merged into the sea is not drawn afloat).
geo::Grid<float> meshedHeights(const Georeferenced& geo, const classify::Coast& coast,
                               double seaLevelM);

// The side of the mesh's tiles: mesh.tile_m, or a whole multiple of it that
// holds at least 16 DEM cells.
double meshTileM(const MeshOptions& options, double cellM);

// `window`: a tile's mesh, on the island's mesh tiles (mesher.hpp); `geo` and
// `coast` then cover those tiles and a few cells more.
Meshing meshTerrain(const MeshOptions& options, const Georeferenced& geo,
                    const classify::Coast& coast,
                    const std::optional<mesh::MeshSettings::IslandWindow>& window = std::nullopt);

} // namespace macchia
