#pragma once
// Stage 1: DEM and image into one local metric frame (PIPELINE.md §1).
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "geo/osm_extract.hpp"
#include "geo/progress.hpp"
#include "geo/rgb_image.hpp"
#include "geo/terrain_params.hpp"
#include "scene/scene.hpp"
#include "stages/hole_verdict.hpp"
#include "stages/lake.hpp"

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

// The co-registered image: RGB at its own resolution over the DEM grid's
// extent, and where it has data. Nodata is a mask, never filled.
using ImageLayer = geo::RgbImage;

// What each DEM grid cell held after the warp (before stages/dem_nodata.hpp
// resolves the holes).
enum DemCell : std::uint8_t {
  kDemData = 0,    // a height from the DEM
  kDemNodata = 1,  // inside the DEM's rectangle, but nodata (or an implausible height)
  kDemOutside = 2, // beyond the DEM's own rectangle
};

struct DemSummary {
  double minM = 0.0, maxM = 0.0;
  std::size_t nodataCells = 0;      // kDemNodata cells
  std::size_t outsideCells = 0;     // kDemOutside cells
  std::size_t implausibleCells = 0; // heights beyond +-12000 m taken as nodata
  // Set by resolveDem: kDemNodata cells made sea / filled as land (cells
  // outside the DEM are always filled from their neighbours, sea or land).
  std::size_t nodataSeaCells = 0, nodataFilled = 0;
  // Set by resolveDem's coast fusion (stages/coast_fusion.hpp).
  std::size_t fusedRaised = 0, fusedLowered = 0, fusedEdge = 0;
  // Set by resolveDem with [sea] from = "osm" (stages/osm_shore.hpp).
  bool osmShore = false;
  std::size_t osmSeaCells = 0, osmLandCells = 0, osmLowered = 0, osmRaised = 0;
  // Set by resolveDem: the holes, largest first (at most kReportedHoles).
  std::vector<HoleVerdict> holes;
  std::vector<std::string> sources; // as written in the scene, or "synthetic fBm"
};

// [osm]: what of the extract the stages read, in the frame. Land use is a
// code grid on the class grid (as a land-cover map): code k + 1 is tags[k],
// the smaller area winning where areas overlap.
// A tagged tree (natural=tree, or one of a tree_row) in the frame.
struct OsmTree {
  geo::LocalXY at;
  std::string genus, species, leafType; // as tagged ("" when not)
};

// A polygon whose outer ring's centre lies in the frame (a building, a
// building:part, a pool or a pond), with its tags.
struct OsmShape {
  std::int64_t id = 0;
  bool relation = false, part = false;
  geo::OsmTags tags;
  std::vector<std::vector<geo::LocalXY>> rings; // outer, then holes
};
// A highway line reaching into the frame.
struct OsmWay {
  std::int64_t id = 0;
  geo::OsmTags tags;
  std::vector<geo::LocalXY> points;
};

struct OsmLayer {
  geo::Grid<float> landuse;      // NaN where no tagged area holds a cell's centre
  std::vector<std::string> tags; // "landuse=forest", "natural=scrub", "building", ...
  std::vector<std::vector<geo::LocalXY>> coastline; // natural=coastline ways
  std::vector<OsmTree> trees;                       // natural=tree nodes, tree_row lines
  std::vector<OsmShape> buildings;
  std::vector<OsmShape> water; // natural=water, reservoirs, basins, swimming pools
  std::vector<OsmWay> highways;
  std::size_t areas = 0, lines = 0, nodes = 0, landuseAreas = 0, coastlineWays = 0;
  geo::LonLatBox bounds; // the extract's
};

struct Georeferenced {
  geo::LocalFrame frame = geo::LocalFrame::enu(0, 0);
  geo::LonLatBox extent;
  // NaN at holes until resolveDem fills them or makes them sea.
  geo::Grid<float> elevationM;
  geo::Grid<std::uint8_t> demCells; // DemCell per DEM grid cell
  geo::Grid<std::uint8_t> demSea;   // after resolveDem: 1 where a hole became sea
  Lakes lakes;                      // after resolveDem: inland water at its own level
  geo::TerrainParams terrain;       // after resolveDem
  std::optional<ImageLayer> image;
  // [landcover]: the map's values on the image's grid, else the DEM's (the
  // most frequent under a cell when the map is finer, the nearest else); NaN
  // where it has none.
  std::optional<geo::Grid<float>> landcover;
  double landcoverCellM = 0.0; // the map's own spacing
  std::optional<OsmLayer> osm;
  DemSummary dem;
  // The scene's [[rasters]] on the DEM grid, holes filled (name -> grid).
  std::map<std::string, geo::Grid<float>> custom;
};

// Everything a georeferencing run needs, checked before any work: files open,
// band counts, georeferencing, overlap, size limits. Throws InputError.
struct GeorefPlan {
  geo::LocalFrame frame = geo::LocalFrame::enu(0, 0);
  geo::LonLatBox extent;
  geo::GridSpec demGrid;
  std::optional<geo::GridSpec> imageGrid;
  // What a user should know about the inputs together (report.json warnings):
  // WGS 84 data over a raster whose CRS names no datum.
  std::vector<std::string> warnings;
};

class Georeferencer {
public:
  explicit Georeferencer(const GeoreferenceOptions& options); // opens and validates the inputs
  ~Georeferencer();
  const GeorefPlan& plan() const { return plan_; }
  // The DEM and image on the local grid. The DEM's holes stay NaN (marked in
  // demCells) until resolveDem, which needs the classified image.
  Georeferenced run(const ProgressFn& progress = {}) const;

private:
  struct Sources;
  void markDemCells(Georeferenced& out) const;
  const GeoreferenceOptions& scene_;
  std::unique_ptr<Sources> sources_;
  GeorefPlan plan_;
};

namespace geo {
class RasterSource;
}
// The default cell of a raster: its finer pixel spacing in metres, never
// under a quarter of the coarser; and that rounded to 3 significant digits.
double finerSpacing(const geo::RasterSource& s);
double roundCell(double cellM);

} // namespace macchia
