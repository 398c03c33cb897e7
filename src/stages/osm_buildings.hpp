#pragma once
// OpenStreetMap's buildings (issue 37): every building and building:part
// polygon of the extract in the frame, with its holes, standing on the drawn
// terrain. Heights from `height` (metres, feet), else `building:levels` x the
// storey height (+ `roof:levels`), else [town]'s storey weights (a draw seeded
// by the OSM id); up to kMaxOsmBuildingM. `min_height` / `building:min_level`
// lift a part's walls. Roofs by `roof:shape` (flat; gabled and its kin;
// hipped and its kin), `roof:height` / `roof:levels`; colours by
// `building:colour` / `roof:colour` (CSS names, #rgb, #rrggbb), else by
// `building:material` / `roof:material`, else [town]'s palette. An outline
// with building:parts inside is not drawn: its parts are (Simple 3D Buildings).
// Swimming pools and ponds too small for a lake are footprints too: a rim a
// little over the ground round a flat top of water.
#include "geo/terrain_surface.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"
#include "stages/scattering.hpp"
#include "stages/town.hpp"
#include "town/footprints.hpp"

#include <array>
#include <vector>

namespace macchia {

constexpr double kMaxOsmBuildingM = 300.0;   // taller tags are clipped (and counted)
constexpr double kMaxOsmGroundSpanM = 200.0; // more ground rise under one: not drawn

struct OsmBuildingStats {
  std::size_t shapes = 0;         // building and building:part polygons in the frame
  std::size_t parts = 0;          // of them, building:parts
  std::size_t outlinesHidden = 0; // outlines whose parts are drawn instead
  std::size_t noArea = 0;         // polygons too small or broken to draw
  std::size_t steepGround = 0;    // over more than kMaxOsmGroundSpanM of ground rise
  std::size_t heightTagged = 0, levelsTagged = 0, roofTagged = 0, colourTagged = 0;
  std::size_t badTags = 0;            // values that are not a number, colour or shape
  std::size_t heightsClipped = 0;     // tags above kMaxOsmBuildingM
  std::size_t skeletonFallbacks = 0;  // hipped roofs drawn flat (the skeleton failed)
  std::array<std::size_t, 3> roofs{}; // flat, hipped, gabled (drawn)
  double footprintM2 = 0;             // drawn footprints
  // Pools and ponds smaller than a lake (kMinLakeCells DEM cells): basins of
  // water at their rim's level, in gardens and on roofs.
  std::size_t pools = 0;
  double poolM2 = 0;
  double seconds = 0;
};

struct OsmBuildings {
  // Heights relative to the ground until standFootprintsOnGround: bottomM is
  // min_height, eavesM the walls' height, topM the building's.
  std::vector<town::Footprint> footprints;
  OsmBuildingStats stats;
};

// `demCellM`: water areas under 4 DEM cells are pools (larger ones are lakes).
OsmBuildings osmBuildings(const OsmLayer& osm, const TownOptions& town, double demCellM);

// Sets each footprint's base, bottom, eaves and top over `ground` and meshes
// it (stages/footprint_mesh.hpp). Tagged heights count from the lowest ground
// under the footprint, drawn ones from the highest (as the generated town's).
void standFootprintsOnGround(OsmBuildings& b, const geo::TerrainSurface& ground);

// No plant stands inside a drawn footprint (its collision disc touching it),
// no grass instance inside one.
CoverCleared clearFootprintsOfCover(Scattering& cover, const std::vector<town::Footprint>& f);

} // namespace macchia
