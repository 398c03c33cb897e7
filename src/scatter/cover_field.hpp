#pragma once
#include "geo/grid.hpp"
#include "geo/terrain_surface.hpp"
#include "scatter/weight_grid.hpp"

#include <cstdint>
#include <vector>

namespace macchia::scatter {

// Where cover may grow and how much each species wants a spot: per-species
// weight rasters (Eq. 1, precomputed) and the one sea mask. Non-owning.
struct CoverField {
  geo::GridSpec extent;                         // the DEM grid: nothing outside it
  const geo::Grid<std::uint8_t>* sea = nullptr; // DEM grid, 1 = sea
  const geo::DemSurface* surface = nullptr;     // its sea test: the shore distance
  std::vector<const WeightGrid*> weights;       // per species of the scene

  bool inside(double x, double y) const { return extent.contains(x, y); }
  // On land: the sea mask's cell is land and the point is on the land side of the shore.
  bool onLand(double x, double y) const {
    const auto& s = sea->spec();
    const int c = std::clamp(int(std::floor(s.colOf(x) + 0.5)), 0, s.width - 1);
    const int r = std::clamp(int(std::floor(s.rowOf(y) + 0.5)), 0, s.height - 1);
    if ((*sea)(c, r)) return false;
    return !surface || !surface->inSea(x, y);
  }
  double weight(int species, double x, double y) const {
    return weights[std::size_t(species)]->sample(x, y);
  }
};

} // namespace macchia::scatter
