#pragma once
#include "geo/grid.hpp"

#include <array>
#include <cstdint>

namespace macchia::classify {

// Atmospheric blue shift: the path radiance that scattering adds grows towards
// short wavelengths. Dark-object subtraction after Chavez (1988): the haze has
// the spectrum of a relative scattering model λ^-n; its strength is the largest
// that the dark objects (a low percentile of each band) allow, so no band's
// dark object goes below zero. That haze is subtracted from every pixel.
struct HazeSettings {
  bool enabled = true;
  double darkPercentile = 0.1;     // % of the darkest valid pixels taken as the dark object
  double scatteringExponent = 2.0; // n: 4 very clear (Rayleigh), 2 clear, 1 moderate, 0.5 hazy
  std::array<double, 3> wavelengthsNm{655.0, 562.0, 482.0}; // Landsat 8 OLI B4, B3, B2
  double strength = 1.0; // share of the estimated haze that is removed
};

struct HazeCorrection {
  std::array<double, 3> darkObject{};                   // per-channel dark-object values found
  std::array<double, 3> haze{};                         // per-channel offsets subtracted
  std::array<std::array<std::uint8_t, 256>, 3> table{}; // corrected value per input value
};

// `mask` (optional) selects the pixels the dark object is searched in.
HazeCorrection estimateHaze(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* mask,
                            const HazeSettings& settings);
HazeCorrection identityHaze();
geo::Grid<geo::Rgb8> applyHaze(const geo::Grid<geo::Rgb8>& rgb, const HazeCorrection& haze);

} // namespace macchia::classify
