#pragma once
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::geo {

// GDAL's multidirectional hillshade of a metric elevation grid, 1..255 (edges computed).
Grid<std::uint8_t> hillshade(const Grid<float>& elevationM);

} // namespace macchia::geo
