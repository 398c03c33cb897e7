#pragma once
// A lake as the DEM stage found it (stages/lakes.hpp), carried by the
// georeferenced grids to the coast and the outputs.
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace macchia {

struct Lake {
  double levelM = 0.0; // the water surface
  std::size_t cells = 0;
  double areaKm2 = 0.0;
  geo::LonLat centre{};
  std::string source; // "dem": the DEM's flat; "image": the image's water on flat ground
};

struct Lakes {
  geo::Grid<std::uint16_t> ids; // 0: no lake; k + 1: lakes[k]. Empty when there is none.
  std::vector<Lake> lakes;      // largest first
};

} // namespace macchia
