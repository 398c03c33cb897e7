#pragma once
// Stage 5: terrain cover (PIPELINE.md §6).
#include "classify/coast.hpp"
#include "scatter/collision_scatter.hpp"
#include "scatter/crop_rows.hpp"
#include "scatter/plants.hpp"
#include "scatter/survival.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"

#include <optional>
#include <vector>

namespace macchia {

// The extract's tagged trees in the scatter ([osm]): placed as the scene's
// species their tags name, the other plants cleared from round them.
struct OsmTreeStats {
  std::uint64_t tagged = 0;       // in the frame
  std::uint64_t placed = 0;       // on land, as a species of the scene
  std::uint64_t bySpeciesTag = 0; // species or genus tag matched a scene species
  std::uint64_t plantsCleared = 0;
};

struct Scattering {
  scatter::GrassField grass;          // details, per region
  std::vector<scatter::Plant> plants; // high cover: the final result
  std::vector<scatter::Plant>
      collisionOnly; // the collision scatter at full density (Fig. 4 middle)
  scatter::CollisionStats collisionStats;
  scatter::SurvivalStats survivalStats;
  // Per scene species: the plants its density_per_ha and weights ask for
  // (high cover; 0 for grass).
  std::vector<std::size_t> expectedPerSpecies;
  // What stood at the end of the scatter, per scene species (before buildings
  // took their ground: report buildings.plants_removed).
  std::vector<std::size_t> placedPerSpecies;
  OsmTreeStats osmTrees;
  scatter::CropRowsResult crops; // [[crops]]: rows on crop land
  double gridSeconds = 0, collisionSeconds = 0, survivalSeconds = 0;
};

// The share of a high-cover species' weight kept on each cell of `grid`: 1 but
// where the image shows water (0) or built land (scatter.garden_share), by the
// classes' smoothed memberships; empty without classes.
geo::Grid<float> highCoverKept(const ScatterOptions& options,
                               const std::optional<Classification>& classes,
                               const geo::GridSpec& grid);

// The splat grid the weights are computed on: over geo's DEM grid, or for a
// tile (`island`: a window of the island's regions, which hold the island's
// corner and extent) the cells of the island's splat grid that cover it, so
// that a tile samples the island's cells whatever the DEM's spacing.
geo::GridSpec weightGrid(const ScatterOptions& options, const geo::GridSpec& dem,
                         const scatter::RegionGrid* island = nullptr);

// Per-species weight rasters (Eq. 1) on weightGrid, one per scene species,
// high cover times highCoverKept.
std::vector<scatter::WeightGrid> speciesWeights(const ScatterOptions& options,
                                                const Georeferenced& geo,
                                                const std::optional<Classification>& classes,
                                                const classify::Coast& coast,
                                                const scatter::RegionGrid* island = nullptr);

// nullopt when the scene declares no species. `regions`: a tile's window of
// the island's region grid, core and halo (docs/tiling.md), the grids of `geo`
// and `coast` covering it; null: the regions over geo's own grid. `keep`: the
// tile's core, a window of `regions`: what lies outside it is dropped, and the
// result's regions and expected figures are the core's.
std::optional<Scattering> scatterCover(const ScatterOptions& options, const Georeferenced& geo,
                                       const std::optional<Classification>& classes,
                                       const classify::Coast& coast,
                                       const scatter::RegionGrid* regions = nullptr,
                                       const scatter::RegionGrid* keep = nullptr);

} // namespace macchia
