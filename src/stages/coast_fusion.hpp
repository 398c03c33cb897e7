#pragma once
// The coast follows the image where the image sees it (issue 17). SRTM's
// shoreline is a 90 m product of February 2000: tens of metres off the
// image's water edge, and without the port's later quays and breakwaters.
// Where the image covers the coast, DEM heights are adjusted so the mesh,
// the sea mask and the coastline meet the sea at the image's water edge:
//  - image water (connected to the DEM's sea, 4-connected so it cannot leak
//    through a breakwater's diagonal) on DEM land no higher than
//    coast_height_m is lowered below sea_level_m;
//  - image land on DEM sea is raised above it;
//  - cells at the image's edge get heights that put the sea_level_m contour
//    where the image's water share crosses one half (the pixel edge, or
//    within a pixel where a DEM cell holds several image pixels).
// Elsewhere (no image, water high on a hill, inland water) the DEM's own
// threshold stands.
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"

#include <cstddef>

namespace macchia {

struct CoastFusion {
  std::size_t raised = 0;  // DEM sea cells the image sees as land, raised above sea level
  std::size_t lowered = 0; // DEM land cells the image sees as sea, lowered below it
  std::size_t edge = 0;    // cells along the image's water edge given edge heights
};

// Adjusts geo.elevationM in place (after the DEM's holes are resolved).
CoastFusion fuseImageCoast(const DemOptions& options, Georeferenced& geo,
                           const Classification& classes);

} // namespace macchia
