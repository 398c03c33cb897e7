#pragma once
#include "geo/grid.hpp"
#include "geo/noise.hpp"

#include <cstdint>

namespace macchia::geo {

// A seeded fBm heightmap (the paper's Fig. 1, right) on a grid of the local frame.
struct SyntheticTerrainParams {
  FbmParams fbm;
  double minM = -30.0;
  double maxM = 400.0;
  // 0: none. Otherwise the outer fraction of the half-extent over which the
  // terrain sinks to minM, so an island's edges fall below sea level.
  double islandFalloff = 0.0;
  std::uint64_t seed = 1;
};

Grid<float> makeSyntheticTerrain(const GridSpec& spec, const SyntheticTerrainParams& p);

} // namespace macchia::geo
