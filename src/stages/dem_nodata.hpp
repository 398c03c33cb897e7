#pragma once
// Between classification and the coast: the DEM's holes become sea or filled
// land, then the terrain parameters are computed on the result.
//
// Many island DTMs store the sea as nodata; filling it would raise the sea into
// land. Each hole (8-connected nodata inside the DEM's rectangle) is measured
// and decided by stages/dem_holes.hpp; holes the image calls water beside the
// sea join it. Other holes are voids on land, filled by GDAL's inverse-distance
// fill. nodata_is = "sea" / "fill" decides every hole one way. Sea holes lie
// 1 m below sea_level_m, so the water surface covers them.
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"

#include <optional>
#include <string>
#include <vector>

namespace macchia {

constexpr double kNodataSeaDepthM = 1.0;
constexpr double kFillWarnShare = 0.2;     // more of the grid filled than this: a warning
constexpr std::size_t kReportedHoles = 20; // report.json dem.holes: the largest

// Resolves geo's holes in place (elevationM, demSea, dem counts) and computes
// geo.terrain. Returns warnings for report.json.
std::vector<std::string> resolveDem(const DemOptions& options, Georeferenced& geo,
                                    const std::optional<Classification>& classes);

} // namespace macchia
