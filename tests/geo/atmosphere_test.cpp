#include "geo/atmosphere.hpp"
#include "geo/solar.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia::geo;

namespace {
Dir3 towards(double azimuthDeg, double elevationDeg) {
  const double a = azimuthDeg * M_PI / 180, e = elevationDeg * M_PI / 180;
  return {std::sin(a) * std::cos(e), std::cos(a) * std::cos(e), std::sin(e)};
}
double luma(const Rgb3& c) {
  return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
}
} // namespace

// Straight up from sea level the optical depth is each kind's sea-level
// extinction times its scale height (and the ozone's tent).
TEST(Atmosphere, zenithTransmittanceIsTheColumnsOpticalDepth) {
  const Atmosphere air(40000);
  const auto m = air.at(0);
  const Rgb3 t = air.toSpace(0, 1);
  const double ozone[3] = {0.650e-6, 1.881e-6, 0.085e-6};
  for (std::size_t k = 0; k < 3; ++k) {
    const double mie = m.extinction[k] - m.rayleigh[k];
    const double tau = m.rayleigh[k] * 8000 + mie * 1200 + ozone[k] * 15000;
    EXPECT_NEAR(t[k], std::exp(-tau), 0.01 * std::exp(-tau)) << k;
  }
  EXPECT_LT(t[2], t[1]); // blue is lost first
  EXPECT_LT(t[1], t[0]);
  // Below the horizon the ground is in the way.
  EXPECT_EQ(air.toSpace(10, -0.2)[1], 0.0);
}

// An independent model of the same air: geo::sunTransmittance (libnova's air
// mass, Rayleigh and an aerosol of the same optical depth) agrees on the sun's
// colour within a few per cent down to 10 degrees, once the ozone it leaves
// out is taken along (its layer is high: the plane-parallel air mass).
TEST(Atmosphere, theSunsColourAgreesWithTheAirMassModel) {
  const Atmosphere air(40000);
  const double tauAerosol = (air.at(0).extinction[1] - air.at(0).rayleigh[1]) * 1200;
  for (double el : {90.0, 45.0, 20.0, 10.0}) {
    const Rgb3 a = air.toSpace(0, std::sin(el * M_PI / 180));
    const auto b = sunTransmittance(el, tauAerosol);
    const double ozone[3] = {0.650e-6, 1.881e-6, 0.085e-6};
    for (std::size_t k = 0; k < 3; ++k) {
      const double withOzone = b[k] * std::exp(-ozone[k] * 15000 / std::sin(el * M_PI / 180));
      EXPECT_NEAR(a[k], withOzone, 0.05 * withOzone + 0.005) << el << " deg, channel " << k;
    }
  }
}

// The clear sky: blue overhead, paler and brighter towards the horizon,
// brightest around the sun; at sunset the light near the sun turns warm.
TEST(Atmosphere, theSkyIsBlueAbovePaleAtTheHorizonAndWarmAtSunset) {
  const Atmosphere air(40000);
  const Dir3 noon = towards(180, 60);
  const Rgb3 zenith = air.along(10, {0, 0, 1}, noon, 1e9, 40).inscatter;
  const Rgb3 horizon = air.along(10, towards(0, 2), noon, 1e9, 40).inscatter;
  const Rgb3 nearSun = air.along(10, towards(180, 55), noon, 1e9, 40).inscatter;
  EXPECT_GT(zenith[2], zenith[1]);
  EXPECT_GT(zenith[1], zenith[0]);
  EXPECT_GT(luma(horizon), luma(zenith));
  EXPECT_LT(horizon[2] / horizon[0], zenith[2] / zenith[0]); // whiter
  EXPECT_GT(luma(nearSun), 2 * luma(zenith));
  // The zenith's radiance, per unit solar irradiance: a clear blue sky is
  // ~0.01-0.03 sr^-1 at 550 nm (a white sheet under that sun is 0.28).
  EXPECT_GT(zenith[1], 0.004);
  EXPECT_LT(zenith[1], 0.05);

  const Dir3 sunset = towards(290, 2);
  const Rgb3 atSunset = air.along(10, towards(290, 4), sunset, 1e9, 40).inscatter;
  EXPECT_GT(atSunset[0] / atSunset[2], 1.5 * nearSun[0] / nearSun[2]);
}

// Aerial perspective: the farther, the less of the surface and the more of the
// air; hazier air (a shorter visibility) more so.
TEST(Atmosphere, farTerrainFadesIntoTheHazeAndMoreSoInHazierAir) {
  const Atmosphere clear(80000), hazy(15000);
  const Dir3 sun = towards(235, 47), view = towards(40, -1);
  double lastT = 1, lastL = 0;
  for (double d : {100.0, 1000.0, 5000.0, 20000.0}) {
    const auto p = clear.along(300, view, sun, d);
    EXPECT_LT(p.transmittance[1], lastT) << d;
    EXPECT_GT(luma(p.inscatter), lastL) << d;
    lastT = p.transmittance[1];
    lastL = luma(p.inscatter);
  }
  const auto c = clear.along(300, view, sun, 10000), h = hazy.along(300, view, sun, 10000);
  EXPECT_LT(h.transmittance[1], c.transmittance[1] * 0.7);
  EXPECT_GT(luma(h.inscatter), luma(c.inscatter));
  // Koschmieder: at the visibility's distance along the ground 2 % of the
  // contrast is left.
  const auto v = hazy.along(0, towards(0, 0), sun, 15000, 64);
  EXPECT_NEAR(v.transmittance[1], 0.02, 0.015);
}

TEST(Atmosphere, tablesMatchTheMarchTheyWereBakedFrom) {
  const Atmosphere air(40000);
  const SkyTables t = bakeSkyTables(air, 200, 235, 47);
  ASSERT_EQ(t.sky.size(), std::size_t(t.skyU * t.skyV));
  ASSERT_EQ(t.inscatter.size(), std::size_t(t.airU * t.airV * t.airW));
  // The column at u = 0 (towards the sun's azimuth), v at the middle
  // (horizontal), the last slice (the farthest distance).
  const std::size_t slice = std::size_t(t.airU * t.airV), row = std::size_t(t.airV / 2);
  const auto far = t.transmittance[std::size_t(t.airW - 1) * slice + row * t.airU];
  const auto near = t.transmittance[row * t.airU];
  EXPECT_FLOAT_EQ(near[1], 1.0f);
  EXPECT_LT(far[1], 0.2f);
  // That column against its own march: the direction as the table maps it
  // (u = 0: the sun's azimuth; v: elevation sign(s) s² 90°, s = 2 v - 1).
  const double v = double(row) / (t.airV - 1), sv = 2 * v - 1;
  const Dir3 dir = towards(235, (sv < 0 ? -1 : 1) * sv * sv * 90);
  std::vector<double> marks;
  for (int k = 0; k < t.airW; ++k)
    marks.push_back(t.maxDistanceM * std::pow(double(k) / (t.airW - 1), 2));
  const auto march = air.alongMarks(200, dir, towards(235, 47), marks);
  const auto farIn = t.inscatter[std::size_t(t.airW - 1) * slice + row * t.airU];
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(far[c], march.back().transmittance[c], 1e-6) << c;
    EXPECT_NEAR(farIn[c], march.back().inscatter[c], 1e-6 + 1e-5 * march.back().inscatter[c]) << c;
  }
  for (const auto& s : t.sky)
    for (float c : s)
      EXPECT_TRUE(std::isfinite(c) && c >= 0);
  EXPECT_THROW(Atmosphere(10), std::invalid_argument);
  EXPECT_THROW(Atmosphere(NAN), std::invalid_argument);
}
