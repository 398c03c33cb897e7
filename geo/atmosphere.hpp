#pragma once
// The air between the viewer, the ground and the sun: a spherical atmosphere
// of Rayleigh-scattering molecules (scale height 8 km), aerosol (1.2 km, its
// amount from the visibility) and ozone, with single scattering integrated
// along the ray and multiple scattering from Hillaire's (2020) isotropic
// approximation (a 2-D table of the light scattered twice and more). Red,
// green and blue at 650, 550 and 450 nm, as geo::sunTransmittance.
//
// Radiances are per unit of the sun's irradiance at the top of the air: the
// renderer multiplies by its own sun. Directions are in the local frame (x
// east, y north, z up); the Earth curves below it.
#include <array>
#include <vector>

namespace macchia::geo {

using Rgb3 = std::array<double, 3>;
using Dir3 = std::array<double, 3>;

class Atmosphere {
public:
  // visibilityM: the meteorological range at sea level (Koschmieder,
  // 3.912 / extinction at 550 nm), 1 km .. 500 km.
  explicit Atmosphere(double visibilityM = 40000);
  double visibilityM() const { return visibilityM_; }

  // Extinction, and scattering split by kind, per metre at altitude h.
  struct Medium {
    Rgb3 rayleigh, mie, extinction;
  };
  Medium at(double altitudeM) const;
  // Transmittance from altitude h towards a direction of cosine mu from the
  // zenith to the top of the air; 0 where the ray meets the ground.
  Rgb3 toSpace(double altitudeM, double mu) const;

  // What a viewer at altitude h sees along unit `dir` over `distanceM` (to a
  // surface; up to the top of the air or the ground when it is larger): the
  // light scattered into the ray and the share of the far end's light that
  // gets through. `steps` samples along the ray.
  struct Path {
    Rgb3 inscatter{}, transmittance{1, 1, 1};
  };
  Path along(double altitudeM, const Dir3& dir, const Dir3& sun, double distanceM,
             int steps = 32) const;
  // The same, sampled at `marks` distances along one ray (ascending): one
  // march instead of one per mark.
  std::vector<Path> alongMarks(double altitudeM, const Dir3& dir, const Dir3& sun,
                               const std::vector<double>& marksM, int stepsPerMark = 2) const;

  static constexpr double kGroundRadiusM = 6360e3, kTopRadiusM = 6460e3;

private:
  double visibilityM_;
  Rgb3 rayleigh0_, mie0_, mieExt0_;
  // toSpace on a grid of altitude x mu, and the multiple scattering Psi_ms on
  // altitude x sun cosine (Hillaire 2020, section 5.5).
  static constexpr int kTh = 64, kTmu = 256, kMh = 32, kMmu = 32;
  std::vector<Rgb3> transmittance_, multiple_;
  Rgb3 computeToSpace(double altitudeM, double mu) const;
  Rgb3 multipleAt(double altitudeM, double muSun) const;
  void bakeMultiple();
};

// Tables for the renderer at one camera altitude and sun: the sky's radiance
// by view direction and the aerial perspective by direction and distance.
// Directions are taken relative to the sun's azimuth (the sky is symmetric
// about it): u = |azimuth - sun azimuth| / pi; v maps the view elevation with
// more rows near the horizon, v = 0.5 + 0.5 sign(e) sqrt(|e| / 90°); w maps the
// distance, d = maxDistanceM w^2. Row-major, u fastest, then v, then w.
struct SkyTables {
  int skyU = 64, skyV = 64;
  std::vector<std::array<float, 3>> sky; // skyU x skyV
  int airU = 32, airV = 32, airW = 32;
  double maxDistanceM = 120e3;
  std::vector<std::array<float, 3>> inscatter, transmittance; // airU x airV x airW
};
SkyTables bakeSkyTables(const Atmosphere& air, double cameraAltitudeM, double sunAzimuthDeg,
                        double sunElevationDeg);

} // namespace macchia::geo
