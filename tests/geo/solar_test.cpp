#include "geo/error.hpp"
#include "geo/solar.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <gtest/gtest.h>

using namespace macchia::geo;

namespace {
constexpr double kDeg = M_PI / 180.0;

// NOAA's general solar position (Spencer's series for the declination and the
// equation of time): a second, independent formula, good to ~0.2°, without
// refraction.
// Spencer's fractional year (radians) of a UTC moment: the day of its year
// (std::chrono's calendar) and the hour.
double fractionalYear(const UtcTime& t) {
  using namespace std::chrono;
  const sys_seconds at{seconds{t.unixSeconds}};
  const sys_days day = floor<days>(at);
  const year y = year_month_day{day}.year();
  const double dayOfYear = double((day - sys_days{y / January / 1}).count());
  const double hours = double((at - day).count()) / 3600.0;
  return 2 * M_PI / (y.is_leap() ? 366 : 365) * (dayOfYear + (hours - 12) / 24);
}
double declinationRad(double g) {
  return 0.006918 - 0.399912 * std::cos(g) + 0.070257 * std::sin(g) - 0.006758 * std::cos(2 * g) +
         0.000907 * std::sin(2 * g) - 0.002697 * std::cos(3 * g) + 0.00148 * std::sin(3 * g);
}

SunPosition noaa(const UtcTime& t, double lat, double lon) {
  const double g = fractionalYear(t);
  const double eqtime = 229.18 * (0.000075 + 0.001868 * std::cos(g) - 0.032077 * std::sin(g) -
                                  0.014615 * std::cos(2 * g) - 0.040849 * std::sin(2 * g));
  const double decl = declinationRad(g);
  const double hours = double(t.unixSeconds % 86400) / 3600.0;
  const double tst = hours * 60 + eqtime + 4 * lon; // true solar time, minutes
  const double ha = (tst / 4 - 180) * kDeg;
  const double phi = lat * kDeg;
  const double cosZen =
      std::sin(phi) * std::sin(decl) + std::cos(phi) * std::cos(decl) * std::cos(ha);
  const double zen = std::acos(std::clamp(cosZen, -1.0, 1.0));
  double az =
      std::atan2(std::sin(ha), std::cos(ha) * std::sin(phi) - std::tan(decl) * std::cos(phi));
  az = std::fmod(az / kDeg + 180.0 + 360.0, 360.0);
  return {az, 90 - zen / kDeg};
}

// For the noon invariant.
double declinationDeg(const UtcTime& t) {
  return declinationRad(fractionalYear(t)) / kDeg;
}
} // namespace

TEST(UtcTime, parsesZonesAndRefusesWhatIsNotAMoment) {
  EXPECT_EQ(parseIsoTime("1970-01-01T00:00:00Z", "t").unixSeconds, 0);
  EXPECT_EQ(parseIsoTime("2020-06-05T08:12:00Z", "t").unixSeconds, 1591344720);
  EXPECT_EQ(parseIsoTime("2020-06-05T10:12+02:00", "t").unixSeconds, 1591344720);
  EXPECT_EQ(parseIsoTime("2020-06-05 03:12:00.750-0500", "t").unixSeconds, 1591344720);
  EXPECT_EQ(parseIsoTime("2020-06-05T08:12:00Z", "t").iso(), "2020-06-05T08:12:00Z");
  for (const char* bad :
       {"2020-06-05T08:12:00", "2020-02-30T08:12Z", "2020-06-05", "08:12Z", "2020-06-05T25:00Z",
        "2020-06-05T08:12+15:00", "2020-06-05T08:12Q", "1800-01-01T00:00Z", ""}) {
    try {
      parseIsoTime(bad, "[light] datetime");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const macchia::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("[light] datetime"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(exifTime("2020:06:05 11:12:00", "+03:00")->unixSeconds, 1591344720);
  EXPECT_FALSE(exifTime("2020:06:05 11:12:00", "")); // local to an unknown zone
  EXPECT_FALSE(exifTime("2020:13:05 11:12:00", "+03:00"));
}

TEST(Solar, noonElevationIsNinetyMinusLatitudeLessDeclination) {
  for (double lat : {32.8, 40.0, 0.0, -33.9}) {
    const UtcTime day = parseIsoTime("2020-06-05T00:00:00Z", "t");
    double best = -90;
    for (int m = 0; m < 24 * 60; ++m)
      best = std::max(best, sunPosition({day.unixSeconds + m * 60}, lat, 35.0).elevationDeg);
    const double decl = declinationDeg({day.unixSeconds + 10 * 3600});
    EXPECT_NEAR(best, 90 - std::abs(lat - decl), 0.15) << "latitude " << lat;
  }
}

TEST(Solar, equinoxSunRisesInTheEastAndSetsInTheWest) {
  for (double lat : {0.0, 32.8, 45.0}) {
    const UtcTime day = parseIsoTime("2021-03-20T00:00:00Z", "t");
    double rise = -1, set = -1;
    for (int m = 1; m < 24 * 60; ++m) {
      const SunPosition a = sunPosition({day.unixSeconds + (m - 1) * 60}, lat, 0.0);
      const SunPosition b = sunPosition({day.unixSeconds + m * 60}, lat, 0.0);
      if (a.elevationDeg < 0 && b.elevationDeg >= 0) rise = b.azimuthDeg;
      if (a.elevationDeg >= 0 && b.elevationDeg < 0) set = b.azimuthDeg;
    }
    // Refraction and the day's drift in declination move it under a degree.
    EXPECT_NEAR(rise, 90, 1.2) << "latitude " << lat;
    EXPECT_NEAR(set, 270, 1.2) << "latitude " << lat;
  }
}

TEST(Solar, agreesWithAnIndependentFormula) {
  const UtcTime start = parseIsoTime("2019-01-01T00:00:00Z", "t");
  int compared = 0;
  double worst = 0;
  for (int i = 0; i < 400; ++i) {
    const UtcTime t{start.unixSeconds + std::int64_t(i) * 86400 * 3 + (i * 7919 % 86400)};
    const double lat = -60 + (i * 37 % 120), lon = -180 + (i * 53 % 360);
    const SunPosition a = sunPosition(t, lat, lon), b = noaa(t, lat, lon);
    if (b.elevationDeg < 5) continue; // refraction differs near the horizon
    ++compared;
    // Angle between the two directions: Spencer's series ignores the leap-year
    // phase of the equinox (up to ~0.7° apart here); a wrong zone or sign in
    // either would be degrees to tens of degrees.
    auto dir = [](const SunPosition& p) {
      const double az = p.azimuthDeg * kDeg, el = p.elevationDeg * kDeg;
      return std::array<double, 3>{std::cos(el) * std::sin(az), std::cos(el) * std::cos(az),
                                   std::sin(el)};
    };
    const auto u = dir(a), v = dir(b);
    const double apart =
        std::acos(std::clamp(u[0] * v[0] + u[1] * v[1] + u[2] * v[2], -1.0, 1.0)) / kDeg;
    worst = std::max(worst, apart);
    EXPECT_LT(apart, 0.8) << t.iso() << " " << lat << " " << lon;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(worst, 0.0); // the two formulas are not the same code
}

TEST(Solar, theSamplesOverpassIsAMidMorningSunInTheSouthEast) {
  // Landsat 8 over Haifa, 2020-06-05 08:12 UTC (10:12 local mean solar time).
  const SunPosition s = sunPosition(parseIsoTime("2020-06-05T08:12:00Z", "t"), 32.81, 34.98);
  EXPECT_GT(s.azimuthDeg, 90);
  EXPECT_LT(s.azimuthDeg, 130);
  EXPECT_GT(s.elevationDeg, 55);
  EXPECT_LT(s.elevationDeg, 70);
}
