// Skylines: the render's from its depth buffer, and the coarse-to-fine fit.
#include "classify/sky.hpp"

#include <cmath>
#include <gtest/gtest.h>

using namespace macchia::classify;

TEST(Sky, theDepthBufferGivesTheFirstRowWithGeometry) {
  const int w = 4, h = 6;
  std::vector<float> d(std::size_t(w) * h, 0.0f); // 0: nothing drawn (reversed depth)
  for (int r = 2; r < h; ++r)
    d[std::size_t(r) * w + 0] = 0.3f; // column 0: ground from row 2
  for (int r = 0; r < h; ++r)
    d[std::size_t(r) * w + 1] = 0.5f; // column 1: no sky at all
  d[std::size_t(5) * w + 2] = 1e-7f;  // column 2: a far ridge on the last row
  const std::vector<int> s = skylineFromDepth(d, w, h, 0.0f);
  EXPECT_EQ(s, (std::vector<int>{2, -1, 5, h})); // column 3: all sky
}

TEST(Sky, theFitFindsSubPixelShiftsCoarseToFine) {
  const int w = 400, h = 300;
  auto ridge = [](double x) { return 150 + 40 * std::sin(x / 23.0) + 15 * std::sin(x / 7.0); };
  std::vector<int> photo(w), render(w);
  // photo(x) = render(x - dx) + dy with dx = 7.375, dy = -3.25; skylines are whole rows, so
  // the fit interpolates the render between columns.
  const double dx = 7.375, dy = -3.25;
  for (int x = 0; x < w; ++x) {
    render[std::size_t(x)] = int(std::lround(ridge(x)));
    photo[std::size_t(x)] = int(std::lround(ridge(x - dx) + dy));
  }
  const SkylineFit f = fitSkyline(photo, render, h, 20, 10);
  EXPECT_NEAR(f.dx, dx, 0.2);
  EXPECT_NEAR(f.dy, dy, 0.3);
  EXPECT_LT(f.errorPx, 0.6);
  EXPECT_GT(f.unshiftedPx, 5.0);
  EXPECT_GT(f.columns, w / 2);
  // No search range: only the unshifted error.
  const SkylineFit none = fitSkyline(photo, render, h, 0, 0);
  EXPECT_EQ(none.dx, 0.0);
  EXPECT_EQ(none.errorPx, none.unshiftedPx);
}
