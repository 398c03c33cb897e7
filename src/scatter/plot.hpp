#pragma once
#include "geo/grid.hpp"
#include "scatter/plants.hpp"

#include <vector>

namespace macchia::scatter {

struct PlotWindow {
  double x0 = 0, y1 = 0, sizeM = 300; // west edge, north edge, side
  int pixels = 800;
};

// Circles coloured by species, radius to scale, over a light ground with the
// sea in blue (the paper's Fig. 4), with a legend of the species drawn.
geo::Grid<geo::Rgb8> plotPlants(const PlotWindow& w, const std::vector<Plant>& plants,
                                const std::vector<SpeciesDef>& species,
                                const geo::Grid<std::uint8_t>& sea, const char* title);
geo::Grid<geo::Rgb8> plotGrass(const PlotWindow& w, const GrassField& grass, double cellM,
                               const std::vector<SpeciesDef>& species,
                               const geo::Grid<std::uint8_t>& sea, const char* title);

} // namespace macchia::scatter
