#include "geo/solar.hpp"

#include <algorithm>
#include <cmath>
#include <libnova/airmass.h>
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

std::array<double, 3> sunTransmittance(double elevationDeg, double aerosol550) {
  const double mass = ln_get_airmass(std::max(elevationDeg, 0.0), 750.0);
  constexpr double kMicrons[3] = {0.65, 0.55, 0.45};
  std::array<double, 3> t{};
  for (int k = 0; k < 3; ++k) {
    const double rayleigh = 0.0088 * std::pow(kMicrons[k], -4.05);
    const double aerosol = aerosol550 * std::pow(kMicrons[k] / 0.55, -1.3);
    t[std::size_t(k)] = std::exp(-(rayleigh + aerosol) * mass);
  }
  return t;
}

} // namespace macchia::geo
