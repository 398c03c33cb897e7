#pragma once
// Labelled shapes (geo/labelled_shapes.hpp) onto an image grid: one sample per
// labelled pixel, with the class index of the scene's table.
#include "classify/forest.hpp"
#include "classify/hsv_classes.hpp"
#include "geo/labelled_shapes.hpp"

#include <functional>
#include <string>
#include <vector>

namespace macchia::classify {

struct SampleSet {
  std::vector<TrainingSample> samples;
  std::size_t outside = 0;           // points / polygons off the image or on its nodata
  std::vector<std::size_t> perClass; // samples per class
};

// `toGrid` maps lon/lat into the grid's metres; a label must name a class of
// `classes` (InputError naming the file, the feature and the classes there
// are). A polygon gives every pixel whose centre it holds, thinned evenly to
// at most maxPerPolygon so one big polygon cannot outweigh the rest.
SampleSet trainingSamples(const std::vector<geo::LabelledShape>& shapes, const ClassSet& classes,
                          const std::function<geo::LocalXY(const geo::LonLat&)>& toGrid,
                          const geo::Grid<std::uint8_t>& valid, double blockM,
                          const std::string& file, std::size_t maxPerPolygon = 2000);

} // namespace macchia::classify
