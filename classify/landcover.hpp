#pragma once
// A land-cover map (CORINE, WorldCover, a scene's own) as a class map, and as
// training labels for the forest: pixels of the map's interior, away from its
// class edges, where a 100 m map's class is most likely the ground's.
#include "classify/forest.hpp"
#include "geo/grid.hpp"

#include <cstdint>
#include <utility>
#include <vector>

namespace macchia::classify {

// Each cell's class from its code (`classOf` sorted by code); kNoClass where
// the code is NaN or not listed.
geo::Grid<std::uint8_t> landcoverClassMap(const geo::Grid<float>& codes,
                                          const std::vector<std::pair<double, int>>& classOf);

struct LandcoverSamples {
  std::vector<TrainingSample> samples;
  std::vector<std::size_t> perClass;
  std::size_t interior = 0; // valid interior pixels before thinning
};

// Pixels of `classMap` (also valid in `valid`) whose whole square of
// `edgePx` pixels around them holds their class, thinned evenly (a seeded
// choice) to at most maxPerClass per class; blocks of blockM metres for
// the spatial folds.
LandcoverSamples landcoverSamples(const geo::Grid<std::uint8_t>& classMap,
                                  const geo::Grid<std::uint8_t>& valid, int classCount, int edgePx,
                                  double blockM, std::size_t maxPerClass, std::uint64_t seed);

} // namespace macchia::classify
