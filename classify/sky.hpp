#pragma once
#include "geo/grid.hpp"

#include <vector>

namespace macchia::classify {

// The skyline of a picture: per column, the first row from the top that is not
// sky. Sky is segmented with OpenCV: bright, bluish-or-grey pixels (HSV)
// connected to the top edge. -1 where a column has no sky at all.
std::vector<int> skyline(const geo::Grid<geo::Rgb8>& picture);

// The skyline of a render from its depth buffer (rows top down; `skyDepth`
// where nothing was drawn, the sky): per column the first row holding
// geometry. Exact, where a segmentation of the render's colours would confuse
// pale rock with haze. -1 where a column has no sky, height where it is all
// sky (as skyline()).
std::vector<int> skylineFromDepth(const std::vector<float>& depth, int width, int height,
                                  float skyDepth);

// The shift (columns dx, rows dy, in fractions of a pixel) that best lays the
// render's skyline on the photo's, within |dx| <= maxDx and |dy| <= maxDy:
// photo(x) ~ render(x - dx) + dy, the render's skyline interpolated between
// columns. Searched coarse to fine: a grid of at most 17 x 17 shifts over the
// whole range, then 3 x 3 neighbourhoods at halving steps down to 1/8 px.
struct SkylineFit {
  double dx = 0, dy = 0;
  double errorPx = 0;     // mean |difference| at the best shift
  double unshiftedPx = 0; // at (0, 0)
  int columns = 0;
};
SkylineFit fitSkyline(const std::vector<int>& photo, const std::vector<int>& render, int height,
                      int maxDx, int maxDy);

} // namespace macchia::classify
