#include "geo/horizon.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <random>
#include <tuple>
#include <vector>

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

namespace {
// skyView as it was first written, a cell at a time: the row sweep must give
// its bytes exactly.
Grid<std::uint8_t> skyViewCellByCell(const Grid<float>& z, int directions, double reachM) {
  const GridSpec& g = z.spec();
  Grid<std::uint8_t> out(g, 255);
  const int w = z.width(), h = z.height();
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      double hidden = 0;
      for (int i = 0; i < directions; ++i) {
        const double a = 2 * M_PI * (i + 0.5) / directions, dx = std::sin(a), dy = std::cos(a);
        double best = -1e9;
        for (double d = g.cellM; d <= reachM; d += std::max(g.cellM, 0.08 * d)) {
          const double fc = c + dx * d / g.cellM, fr = r + -dy * d / g.cellM;
          if (fc < 0 || fr < 0 || fc > w - 1 || fr > h - 1) break;
          const int c0 = std::min(int(fc), std::max(0, w - 2));
          const int r0 = std::min(int(fr), std::max(0, h - 2));
          const int c1 = std::min(c0 + 1, w - 1), r1 = std::min(r0 + 1, h - 1);
          const double tx = fc - c0, ty = fr - r0;
          const double top = double(z(c0, r0)) * (1 - tx) + double(z(c1, r0)) * tx;
          const double bottom = double(z(c0, r1)) * (1 - tx) + double(z(c1, r1)) * tx;
          const double rise = (top * (1 - ty) + bottom * ty - double(z(c, r))) / d;
          if (rise > best) {
            best = rise;
            if (best > 1e9) break;
          }
        }
        const double rise = std::max(0.0, best);
        hidden += rise * rise / (1.0 + rise * rise);
      }
      out(c, r) = std::uint8_t(std::lround(255.0 * (1.0 - hidden / directions)));
    }
  return out;
}
} // namespace

TEST(Horizon, skyViewGivesTheCellByCellBytesOnRoughTerrainOfEverySize) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> height(-50.0f, 900.0f);
  std::size_t cells = 0, differ = 0;
  for (const auto& [w, h, cellM] : std::vector<std::tuple<int, int, double>>{
           {1, 1, 30.0}, {2, 1, 30.0}, {1, 5, 30.0}, {3, 7, 1.0}, {97, 61, 30.0}, {64, 80, 5.0}}) {
    Grid<float> z(GridSpec{w, h, 0.0, h * cellM, cellM});
    for (float& v : z.values())
      v = height(rng);
    z.values()[0] = 4e12f; // a rise past 1e9 stops a ray
    for (int directions : {4, 16}) {
      const Grid<std::uint8_t> got = skyView(z, directions, 1500.0);
      const Grid<std::uint8_t> want = skyViewCellByCell(z, directions, 1500.0);
      for (std::size_t i = 0; i < got.values().size(); ++i)
        differ += got.values()[i] != want.values()[i];
      cells += got.values().size();
    }
  }
  EXPECT_EQ(differ, 0u) << "of " << cells << " cells";
}
