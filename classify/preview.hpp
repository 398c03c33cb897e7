#pragma once
#include "classify/hsv_classes.hpp"
#include "geo/contour.hpp"
#include "geo/grid.hpp"

#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace macchia::classify {

// An 8-bit 3-channel cv::Mat (R, G, B; row 0 at the top) as a grid of unit
// cells: for pictures drawn with OpenCV.
geo::Grid<geo::Rgb8> gridFromMat(const cv::Mat& m);

// The class map in class colours (nodata black), scaled up `scale` times, with
// a legend panel: swatch, class name, cover type and share of the image.
geo::Grid<geo::Rgb8> classPreview(const geo::Grid<std::uint8_t>& classMap, const ClassSet& classes,
                                  const std::vector<double>& fractions, int scale);

// Two images side by side with a caption over each (the haze before/after).
geo::Grid<geo::Rgb8> sideBySide(const geo::Grid<geo::Rgb8>& left, const std::string& leftCaption,
                                const geo::Grid<geo::Rgb8>& right, const std::string& rightCaption,
                                const geo::Grid<std::uint8_t>* valid, int scale);

// Draws rings (local metres) over a picture of grid `spec` scaled `scale` times:
// coast in `coast` colour, parts on the scene edge thin and grey.
geo::Grid<geo::Rgb8> drawShoreline(const geo::Grid<geo::Rgb8>& picture, const geo::GridSpec& spec,
                                   const std::vector<geo::RegionPolygon>& land, int scale);
// The same drawn on `picture` itself at scale 1 (no full-size copy).
geo::Grid<geo::Rgb8> drawShoreline(geo::Grid<geo::Rgb8>&& picture, const geo::GridSpec& spec,
                                   const std::vector<geo::RegionPolygon>& land, int scale);

} // namespace macchia::classify
