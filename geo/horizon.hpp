#pragma once
// What the terrain hides of the sky, from the DEM alone: the sun's visibility
// (cast shadows: a valley in the evening) and the sky-view factor (ambient
// occlusion of the sky's light in gorges and wadis). The renderer and the de-lit
// albedo both use them, so the light the albedo divides out is the light drawn.
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::geo {

// 255 where the sun (azimuth clockwise from north, elevation above the horizon)
// is seen from the cell's surface, 0 where terrain within `reachM` hides it; the
// sun's disc (0.53°) makes the edge a ramp. Below the horizon everything is 0.
Grid<std::uint8_t> sunVisibility(const Grid<float>& elevationM, double azimuthDeg,
                                 double elevationDeg, double reachM = 6000.0);

// The share of the sky hemisphere a level surface at each cell sees (0..255 for
// 0..1): 1 - mean over `directions` azimuths of sin²(horizon angle) (the
// horizon found within `reachM`; below-horizontal horizons count as 0).
Grid<std::uint8_t> skyView(const Grid<float>& elevationM, int directions = 16,
                           double reachM = 1500.0);

} // namespace macchia::geo
