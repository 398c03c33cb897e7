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

// The light on a level, open surface (Rec. 709 luma): the sun's share and the sky's.
inline double levelLight(double elevationDeg) {
  const SunAndSky l = lightAt(elevationDeg);
  const auto luma = [](const Rgb& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; };
  return luma(l.sun) * std::max(0.0, std::sin(elevationDeg * M_PI / 180)) + luma(l.sky);
}

// Exposure from that light, as a camera sets it: 0.72 from a sun 60° up on,
// opening up as the sun sinks, part way (the square root of the light's fall,
// at most 3 x: dusk still looks like dusk). The de-lit albedo inverts the tone
// curve at the exposure of its acquisition sun, so the image's own moment
// renders as the image.
inline double exposureAt(double elevationDeg) {
  return 0.72 * std::clamp(std::sqrt(levelLight(60.0) / std::max(1e-6, levelLight(elevationDeg))),
                           1.0, 3.0);
}

// The filmic tone curve (Narkowicz's ACES fit) at an exposure: radiance to
// display-linear 0..1, and back.
inline double toneMap(double c, double exposure = 0.72) {
  c *= exposure;
  return std::clamp((c * (2.51 * c + 0.03)) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
}
inline double inverseToneMap(double y, double exposure = 0.72) {
  // y (2.43 x² + 0.59 x + 0.14) = 2.51 x² + 0.03 x, x = 0.72 c: the root >= 0.
  y = std::clamp(y, 0.0, 0.999);
  const double a = 2.43 * y - 2.51, b = 0.59 * y - 0.03, c = 0.14 * y;
  const double x = (-b - std::sqrt(std::max(0.0, b * b - 4 * a * c))) / (2 * a);
  return std::max(0.0, x) / exposure;
}

} // namespace macchia::texturing
