#include "classify/haze.hpp"
#include "geo/grid.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia;
using namespace macchia::classify;

namespace {
// A varied image (soil, vegetation, water, roofs) with some pixels in deep
// shadow: a dark object that has no haze of its own.
geo::Grid<geo::Rgb8> sceneLike() {
  geo::Grid<geo::Rgb8> g(geo::GridSpec{120, 100, 0, 100, 1});
  for (int r = 0; r < 100; ++r)
    for (int c = 0; c < 120; ++c) {
      const int k = (c / 15 + r / 20) % 4;
      const double t = 0.5 + 0.5 * std::sin(c * 0.37 + r * 0.11);
      const geo::Rgb8 palette[4] = {{160, 130, 95}, {70, 95, 50}, {30, 60, 80}, {210, 205, 200}};
      geo::Rgb8 p = palette[k];
      auto j = [t](std::uint8_t v) {
        return std::uint8_t(std::clamp(v * (0.8 + 0.3 * t), 0.0, 230.0));
      };
      g(c, r) = {j(p.r), j(p.g), j(p.b)};
      if (c < 10 && r < 10) g(c, r) = {0, 0, 0};
    }
  return g;
}
} // namespace

TEST(Haze, removesASyntheticBlueHazeDownToOneLevel) {
  const geo::Grid<geo::Rgb8> clean = sceneLike();
  HazeSettings s;
  s.darkPercentile = 0.5;
  // Path radiance with the model's spectrum: 18 in red, more towards blue.
  std::array<double, 3> h;
  for (int c = 0; c < 3; ++c)
    h[c] = 18.0 * std::pow(s.wavelengthsNm[0] / s.wavelengthsNm[c], 2.0);
  ASSERT_GT(h[2], 30.0);
  geo::Grid<geo::Rgb8> hazy(clean.spec());
  for (std::size_t i = 0; i < clean.values().size(); ++i) {
    const geo::Rgb8 v = clean.values()[i];
    hazy.values()[i] = {std::uint8_t(std::lround(v.r + h[0])),
                        std::uint8_t(std::lround(v.g + h[1])),
                        std::uint8_t(std::lround(v.b + h[2]))};
  }
  const HazeCorrection corr = estimateHaze(hazy, nullptr, s);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(corr.haze[c], h[c], 1.0) << c;
  const geo::Grid<geo::Rgb8> back = applyHaze(hazy, corr);
  int maxErr = 0;
  for (std::size_t i = 0; i < clean.values().size(); ++i) {
    const geo::Rgb8 a = clean.values()[i], b = back.values()[i];
    maxErr = std::max({maxErr, std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
  }
  EXPECT_LE(maxErr, 1); // rounding of the synthetic haze and of the correction
}

TEST(Haze, leavesAHazeFreeImageAlmostAsItIsAndCanBeSwitchedOff) {
  const geo::Grid<geo::Rgb8> clean = sceneLike();
  HazeSettings s;
  s.darkPercentile = 0.5;
  const HazeCorrection corr = estimateHaze(clean, nullptr, s);
  for (int c = 0; c < 3; ++c)
    EXPECT_LE(corr.haze[c], 0.5);
  s.enabled = false;
  const HazeCorrection off = estimateHaze(clean, nullptr, s);
  for (int v = 0; v < 256; ++v)
    EXPECT_EQ(off.table[2][v], v);
}
