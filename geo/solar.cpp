#include "geo/solar.hpp"

#include <cmath>
#include <libnova/refraction.h>
#include <libnova/solar.h>
#include <libnova/transform.h>

namespace macchia::geo {

SunPosition sunPosition(const UtcTime& t, double latDeg, double lonDeg) {
  const double jd = t.julianDay();
  ln_equ_posn equ{};
  ln_get_solar_equ_coords(jd, &equ);
  ln_lnlat_posn observer{lonDeg, latDeg}; // libnova: longitude east positive
  ln_hrz_posn hrz{};
  ln_get_hrz_from_equ(&equ, &observer, jd, &hrz);
  // libnova counts azimuth from the south, westward.
  SunPosition s;
  s.azimuthDeg = std::fmod(hrz.az + 180.0, 360.0);
  // Standard atmosphere (1010 hPa, 10 °C): lifts the sun 0.5° at the horizon.
  s.elevationDeg = hrz.alt + (hrz.alt > -1.0 ? ln_get_refraction_adj(hrz.alt, 1010, 10) : 0.0);
  return s;
}

} // namespace macchia::geo
