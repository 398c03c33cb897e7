#pragma once
// OpenStreetMap's streets and paths (issue 37): every highway line in the
// frame but tunnels and covered ways, clipped to it, a ribbon of a width by
// its class (or its `width`, else `lanes` x 3.25 m) and a surface by its
// `surface` tag (else its class's). Roads get a mesh of their own rather than
// breaklines in the terrain mesher: the terrain's cells (10-90 m) are far
// coarser than a street, breaklines along 3,000 streets would multiply the
// terrain's triangles, and the plants, buildings and renderer would all stand
// on a different surface. A road's cross-section is level at the highest
// ground under it (plus kRoadLiftM), with kerbs down to the ground on either
// side; a bridge runs straight between its ends' heights over what is below.
#include "geo/grid.hpp"
#include "geo/terrain_surface.hpp"
#include "stages/georeference.hpp"
#include "stages/scattering.hpp"
#include "stages/town.hpp"
#include "town/roads.hpp"

#include <map>
#include <string>
#include <vector>

namespace macchia {

constexpr double kRoadLiftM = 0.12;  // over the highest ground across it
constexpr double kRoadStepM = 4.0;   // the ribbon's cross-sections at most this far apart
constexpr double kBridgeDeckM = 1.0; // a bridge's deck thickness
constexpr double kLaneWidthM = 3.25; // a lane, for ways tagged with lanes only

// The width of a highway class with no width or lanes tag, metres; the
// surface it has when its `surface` tag is missing.
double highwayWidthM(const std::string& highway);
town::Surface highwaySurface(const std::string& highway);

struct OsmRoadStats {
  std::size_t ways = 0;    // highway lines reaching into the frame
  std::size_t tunnels = 0; // not drawn: tunnel=* (but "no"), covered=yes
  std::size_t drawn = 0;   // pieces drawn (a way the frame cuts is several)
  std::size_t bridges = 0;
  std::size_t badTags = 0; // width / lanes values that are not numbers in range
  std::map<std::string, double> lengthByClassM, lengthBySurfaceM;
  double lengthM = 0;
  double seconds = 0;
};

struct OsmRoads {
  std::vector<town::Road> roads; // meshes set by meshRoads
  OsmRoadStats stats;
};

// The ways clipped to `frame`'s extent, with their widths and surfaces.
OsmRoads osmRoads(const OsmLayer& osm, const geo::GridSpec& frame);
// The same clipped to [x0, x1] x [y0, y1] (a tile's core, or more).
OsmRoads osmRoads(const OsmLayer& osm, double x0, double y0, double x1, double y1);
// Each road's mesh over `ground`.
void meshRoads(OsmRoads& roads, const geo::TerrainSurface& ground);

// Nothing stands on a drawn road: plants whose trunk lies within the road's
// half width plus their collision radius, grass within its half width, and
// generated buildings that reach within its half width. The tagged trees
// (`keep`: OSM's natural=tree, street trees on the pavement) stay.
struct RoadsCleared {
  std::size_t plants = 0, grass = 0, buildings = 0;
};
RoadsCleared clearRoads(const std::vector<town::Road>& roads, Scattering* cover, Town* town,
                        const std::vector<OsmTree>* keep);

} // namespace macchia
