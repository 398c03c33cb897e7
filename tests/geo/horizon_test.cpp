#include "geo/horizon.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia::geo;

namespace {
// A north-south ridge 100 m high at x = 0 on a level plain, 10 m cells.
Grid<float> ridge() {
  Grid<float> z(GridSpec{400, 40, -2000.0, 200.0, 10.0}, 0.0f);
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const double x = z.spec().centreX(c);
      z(c, r) = float(std::max(0.0, 100.0 - std::abs(x))); // 45° flanks, 100 m either side
    }
  return z;
}
} // namespace

TEST(Horizon, aLowWesternSunLeavesTheLeeOfARidgeInShadow) {
  const Grid<float> z = ridge();
  const Grid<std::uint8_t> seen = sunVisibility(z, 270.0, 10.0);
  const int row = 20;
  auto at = [&](double x) { return seen(int(std::floor((x + 2000.0) / 10.0)), row); };
  // The ridge's top at 100 m hides the sun up to 100 / tan 10° = 567 m east of it.
  EXPECT_EQ(at(-600), 255); // west of the ridge: facing the sun
  EXPECT_EQ(at(150), 0);
  EXPECT_EQ(at(450), 0);
  EXPECT_EQ(at(750), 255);
  // High sun: no cast shadow anywhere; below the horizon: none seen.
  const Grid<std::uint8_t> noon = sunVisibility(z, 270.0, 60.0);
  for (int c = 0; c < z.width(); ++c)
    EXPECT_GT(noon(c, row), 250) << c;
  const Grid<std::uint8_t> night = sunVisibility(z, 270.0, -5.0);
  EXPECT_EQ(night(300, row), 0);
}

TEST(Horizon, skyViewIsWholeOnAPlainAndLessAtTheFootOfARidge) {
  const Grid<float> z = ridge();
  const Grid<std::uint8_t> sky = skyView(z);
  const int row = 20;
  EXPECT_EQ(sky(10, row), 255);            // 1.9 km away: the ridge is a 3° rise
  EXPECT_LT(sky(190, row), sky(150, row)); // the foot (100 m out) sees less than 500 m out
  EXPECT_LT(sky(190, row), 235);
}
