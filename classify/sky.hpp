#pragma once
#include "geo/grid.hpp"

#include <vector>

namespace macchia::classify {

// The skyline of a picture: per column, the first row from the top that is not
// sky. Sky is segmented with OpenCV: bright, bluish-or-grey pixels (HSV)
// connected to the top edge. -1 where a column has no sky at all.
std::vector<int> skyline(const geo::Grid<geo::Rgb8>& picture);

// The shift (columns dx, rows dy) that best lays the render's skyline on the
// photo's, within |dx| <= maxDx and |dy| <= maxDy: photo(x) ~ render(x - dx) + dy.
struct SkylineFit {
  int dx = 0, dy = 0;
  double errorPx = 0;     // mean |difference| at the best shift
  double unshiftedPx = 0; // at (0, 0)
  int columns = 0;
};
SkylineFit fitSkyline(const std::vector<int>& photo, const std::vector<int>& render, int height,
                      int maxDx, int maxDy);

} // namespace macchia::classify
