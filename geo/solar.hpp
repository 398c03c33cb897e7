#pragma once
// Where the sun stands at a moment and a place (libnova: VSOP87 with nutation
// and aberration), as the renderer's light wants it.
#include "geo/utc_time.hpp"

#include <array>

namespace macchia::geo {

struct SunPosition {
  double azimuthDeg = 0;   // clockwise from north
  double elevationDeg = 0; // above the horizon, with atmospheric refraction
};

SunPosition sunPosition(const UtcTime& t, double latDeg, double lonDeg);

// The share of direct sunlight that crosses the air to sea level in red, green
// and blue (650, 550, 450 nm): Rayleigh (0.0088 λ^-4.05) and a summer
// Mediterranean aerosol (optical depth `aerosol550` at 550 nm, Ångström 1.3),
// along libnova's air mass for that elevation (a spherical atmosphere 1/750 of
// the Earth's radius thick: 38 air masses at the horizon, not infinity).
std::array<double, 3> sunTransmittance(double elevationDeg, double aerosol550 = 0.15);

} // namespace macchia::geo
