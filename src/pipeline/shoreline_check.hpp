#pragma once
// How far a coastline lies from a shoreline digitised by hand ([sea]
// reference_shoreline): the distance from points every 5 m along the
// reference to the nearest coast segment (scene-edge parts excluded).
#include "classify/coast.hpp"
#include "geo/local_frame.hpp"

#include <string>
#include <vector>

namespace macchia {

struct ShorelineDistance {
  double referenceLengthM = 0.0;
  double meanM = 0.0, medianM = 0.0, p90M = 0.0;
};

// The reference's lines in the local frame (geo/labelled_shapes.hpp readLines).
std::vector<std::vector<geo::LocalXY>> readReferenceShoreline(const std::string& path,
                                                              const geo::LocalFrame& frame);

ShorelineDistance shorelineDistance(const std::vector<std::vector<geo::LocalXY>>& reference,
                                    const classify::Coast& coast, const geo::GridSpec& grid);

} // namespace macchia
