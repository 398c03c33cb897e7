#pragma once
// Built land as a town (issue 20): blocks along a street grid inside the class
// map's built area, lots in the blocks, a building on most lots.
#include "classify/coast.hpp"
#include "geo/grid.hpp"
#include "geo/terrain_surface.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/scattering.hpp"
#include "town/buildings.hpp"
#include "town/footprints.hpp"

#include <array>
#include <functional>
#include <vector>

namespace macchia {

struct Town {
  std::vector<town::Building> buildings; // base and eaves set by standOnGround
  double builtAreaM2 = 0;                // the class map's built land pixels
  double footprintM2 = 0;                // the buildings' footprints
  double onBuiltM2 = 0;                  // of them, on built pixels (sampled 8 x 8 each)
  std::array<std::size_t, 6> storeys{};  // buildings of 1..6 storeys
  std::size_t tiled = 0, districts = 0, blocks = 0, lots = 0, overlapping = 0;
  std::size_t osmDistricts = 0; // districts left to OSM's buildings (they hold one)
  std::size_t onOsm = 0;        // generated buildings dropped for touching an OSM one
  double seconds = 0;
};

// The layout, on the class map's grid. Districts of town.district_m each take
// a street grid turned along the contours (the mean direction of the DEM's
// gradient over their built land, doubled-angle averaged; on the flat, the
// built land's own long axis, from OpenCV's minAreaRect); its blocks (jittered
// sizes, staggered rows) are split into two rows of lots back to back, each lot
// built on but a share left open, with setbacks; a building stays when
// town.min_on_built of its footprint lies on built land pixels, the ground
// under it rises no more than 6 m, and it overlaps no building already placed
// (CGAL on the footprints, across district borders). Storeys are drawn from
// town.storey_weights leaning taller deeper inside the built area (OpenCV's
// distance transform); roofs tiled by town.tiled_roof_share (more on low
// houses). Built land on strips narrower than kMinTownLandWidthM (breakwaters,
// piers, moles: built land in the class map, but no block belongs there) is
// left empty when `coast` is given: a point is on wide land when a disc of
// half that width (plus half a DEM cell: the traced shore's own uncertainty on
// each side) within that distance of it fits on land, measured to the traced
// shoreline itself. With `osm` (OpenStreetMap's buildings), a district that
// holds one's centre is left to OSM, and no generated building touches one.
// Deterministic for the scene's seed; districts run in parallel.
constexpr double kMinTownLandWidthM = 60.0;
Town layOutTown(const TownOptions& options, const geo::Grid<float>& elevationM,
                const Classification& classes, const geo::Grid<std::uint8_t>& sea,
                const classify::Coast* coast = nullptr,
                const std::vector<town::Footprint>* osm = nullptr);

// Sets each building's base (the lowest drawn ground under its footprint) and
// eaves (its storeys over the highest), on `ground`.
void standOnGround(std::vector<town::Building>& buildings, const geo::TerrainSurface& ground,
                   double storeyM);

// No plant stands inside a building: high cover whose collision disc touches a
// footprint, and grass inside one, are removed.
struct CoverCleared {
  std::size_t plants = 0, grass = 0;
};
CoverCleared clearBuildingsOfCover(Scattering& cover, const std::vector<town::Building>& buildings);
// The same for `count` shapes of any kind: their bounds (x0, y0, x1, y1) and
// whether a point lies within a margin of shape i.
CoverCleared clearCover(Scattering& cover, std::size_t count,
                        const std::function<std::array<double, 4>(std::size_t)>& bounds,
                        const std::function<bool(std::size_t, double, double, double)>& near);

} // namespace macchia
