#pragma once
// One DEM hole as the nodata rule saw it (stages/dem_holes.hpp decides;
// report.json dem.holes lists the largest).
#include "geo/local_frame.hpp"

#include <cstddef>
#include <string>

namespace macchia {

struct HoleVerdict {
  std::size_t cells = 0;
  double areaKm2 = 0.0;
  geo::LonLat centre{};    // the hole's centroid, for messages
  std::string edges;       // the scene edges it touches ("north, west"), empty if none
  double gridShare = 0.0;  // hole cells / cells of the DEM's rectangle
  double frameShare = 0.0; // share of the rectangle's border cells in the hole
  std::size_t rimCells = 0;
  double lowRimShare = 0.0;      // rim cells at or below coast_height_m
  double rimLowM = 0.0;          // the rim's 5th-percentile height
  double belowRimShare = 0.0;    // the DEM's valid cells lower than rimLowM
  double risesShare = 0.0;       // rim cells whose ground further inland stands higher
  double imageWaterShare = -1.0; // of the imaged cells; -1: the image covers too little
  bool sea = false;
  bool sure = true;   // false: the evidence was split (a warning says so)
  std::string reason; // one phrase: why it was decided so
};

} // namespace macchia
