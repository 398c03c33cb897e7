#pragma once
// Between classification and the coast: the DEM's holes become sea or filled
// land, then the terrain parameters are computed on the result.
//
// Many island DTMs store the sea as nodata; filling it would raise the sea into
// land. A hole (8-connected nodata, including the grid beyond the DEM's own
// rectangle) is sea when
//  - it touches the scene edge and most of its valid rim is at or below
//    coast_height_m (a void on a mountain at the edge has a high rim), or
//  - the image covers at least min_image_share of it, at least water_share of
//    that is water, and it touches the sea (an edge hole made sea, or DEM cells
//    at or below sea_level_m that reach the scene edge).
// Other holes are voids on land, filled by GDAL's inverse-distance fill.
// nodata_is = "sea" / "fill" decides every hole one way. Sea holes lie 1 m
// below sea_level_m, so the water surface covers them.
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"

#include <optional>
#include <string>
#include <vector>

namespace macchia {

constexpr double kNodataSeaDepthM = 1.0;
constexpr double kFillWarnShare = 0.2; // more of the grid filled than this: a warning

// Resolves geo's holes in place (elevationM, demSea, dem counts) and computes
// geo.terrain. Returns warnings for report.json.
std::vector<std::string> resolveDem(const DemOptions& options, Georeferenced& geo,
                                    const std::optional<Classification>& classes);

} // namespace macchia
