#pragma once
// The terrain's light as the renderer draws it (render/shaders/terrain.frag and
// common.glsl), on the CPU: the de-lit albedo divides exactly this out of the
// image, so that lighting it again with the image's own sun gives the image back.
#include "geo/solar.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace macchia::texturing {

using Rgb = std::array<double, 3>;
inline constexpr Rgb kSunColour{1.45, 1.36, 1.20};  // linear radiance of direct sun, overhead
inline constexpr Rgb kSkyAmbient{0.30, 0.36, 0.46}; // sky light on a level surface, sun high

// The light of a sun at this elevation: the direct beam reddens and dims
// through the air (geo::sunTransmittance, relative to the sun overhead); the
// sky's light falls to a quarter at the horizon (twilight), as sqrt(sin h).
struct SunAndSky {
  Rgb sun, sky;
};
inline SunAndSky lightAt(double elevationDeg) {
  const auto t = geo::sunTransmittance(elevationDeg), top = geo::sunTransmittance(90.0);
  const double h = std::clamp(elevationDeg, 0.0, 90.0) * M_PI / 180.0;
  const double sky = 0.25 + 0.75 * std::sqrt(std::sin(h));
  SunAndSky l;
  for (std::size_t k = 0; k < 3; ++k) {
    l.sun[k] = elevationDeg > -0.3 ? kSunColour[k] * t[k] / top[k] : 0.0;
    l.sky[k] = kSkyAmbient[k] * sky;
  }
  return l;
}

// Radiance per unit albedo on a surface of unit normal n under a sun in unit
// direction s: direct sun (Lambert) where the terrain lets it through
// (`sunSeen` 0..1, geo::sunVisibility) + sky (more on open, level ground; less
// where the terrain hides it: `skySeen` 0..1, geo::skyView).
inline Rgb shading(const SunAndSky& light, const std::array<double, 3>& n,
                   const std::array<double, 3>& s, double sunSeen = 1.0, double skySeen = 1.0) {
  const double direct = std::max(0.0, n[0] * s[0] + n[1] * s[1] + n[2] * s[2]) * sunSeen;
  const double sky = (0.55 + 0.45 * n[2]) * skySeen;
  return {light.sun[0] * direct + light.sky[0] * sky, light.sun[1] * direct + light.sky[1] * sky,
          light.sun[2] * direct + light.sky[2] * sky};
}

// The filmic tone curve (Narkowicz's ACES fit, exposure 0.72): radiance to
// display-linear 0..1, and back.
inline double toneMap(double c) {
  c *= 0.72;
  return std::clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
inline double inverseToneMap(double y) {
  // y (2.43 x² + 0.59 x + 0.14) = 2.51 x² + 0.03 x, x = 0.72 c: the root >= 0.
  y = std::clamp(y, 0.0, 0.999);
  const double a = 2.43 * y - 2.51, b = 0.59 * y - 0.03, c = 0.14 * y;
  const double x = (-b - std::sqrt(std::max(0.0, b * b - 4 * a * c))) / (2 * a);
  return std::max(0.0, x) / 0.72;
}

} // namespace macchia::texturing
