#pragma once
// Stage 1: DEM and image into one local metric frame (PIPELINE.md §1).
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "geo/progress.hpp"
#include "geo/rgb_image.hpp"
#include "geo/terrain_params.hpp"
#include "scene/scene.hpp"

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

// The co-registered image: RGB at its own resolution over the DEM grid's
// extent, and where it has data. Nodata is a mask, never filled.
using ImageLayer = geo::RgbImage;

struct DemSummary {
  double minM = 0.0, maxM = 0.0;
  std::size_t nodataFilled = 0;
  std::vector<std::string> sources; // as written in the scene, or "synthetic fBm"
};

struct Georeferenced {
  geo::LocalFrame frame = geo::LocalFrame::enu(0, 0);
  geo::LonLatBox extent;
  geo::Grid<float> elevationM;
  geo::TerrainParams terrain;
  std::optional<ImageLayer> image;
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
};

class Georeferencer {
public:
  explicit Georeferencer(const GeoreferenceOptions& options); // opens and validates the inputs
  ~Georeferencer();
  const GeorefPlan& plan() const { return plan_; }
  Georeferenced run(const ProgressFn& progress = {}) const;

private:
  struct Sources;
  const GeoreferenceOptions& scene_;
  std::unique_ptr<Sources> sources_;
  GeorefPlan plan_;
};

} // namespace macchia
