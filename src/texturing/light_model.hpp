#pragma once
// The terrain's light as the renderer draws it (render/shaders/terrain.frag and
// common.glsl), on the CPU: the de-lit albedo divides exactly this out of the
// image, so that lighting it again with the image's own sun gives the image back.
#include <algorithm>
#include <array>
#include <cmath>

namespace macchia::texturing {

using Rgb = std::array<double, 3>;
inline constexpr Rgb kSunColour{1.45, 1.36, 1.20};  // linear radiance of direct sun
inline constexpr Rgb kSkyAmbient{0.30, 0.36, 0.46}; // sky light on a level surface

// Radiance per unit albedo on a surface of unit normal n under a sun in unit
// direction s: direct sun (Lambert) + sky (more on open, level ground).
inline Rgb shading(const std::array<double, 3>& n, const std::array<double, 3>& s) {
  const double direct = std::max(0.0, n[0] * s[0] + n[1] * s[1] + n[2] * s[2]);
  const double sky = 0.55 + 0.45 * n[2];
  return {kSunColour[0] * direct + kSkyAmbient[0] * sky,
          kSunColour[1] * direct + kSkyAmbient[1] * sky,
          kSunColour[2] * direct + kSkyAmbient[2] * sky};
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
