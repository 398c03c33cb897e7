#pragma once
// Where the sun stands at a moment and a place (libnova: VSOP87 with nutation
// and aberration), as the renderer's light wants it.
#include "geo/utc_time.hpp"

namespace macchia::geo {

struct SunPosition {
  double azimuthDeg = 0;   // clockwise from north
  double elevationDeg = 0; // above the horizon, with atmospheric refraction
};

SunPosition sunPosition(const UtcTime& t, double latDeg, double lonDeg);

} // namespace macchia::geo
