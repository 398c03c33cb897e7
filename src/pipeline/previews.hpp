#pragma once
#include "geo/grid.hpp"
#include "io/image_file.hpp"

namespace macchia {

// Shaded relief for a quick look: hypsometric tint by height above
// `seaLevelM`, multiplied by a hillshade. Sea is blue where `sea` says so
// (given), else at or below sea level.
io::Image8 reliefPreview(const geo::Grid<float>& elevationM, const geo::Grid<std::uint8_t>& shade,
                         double seaLevelM, const geo::Grid<std::uint8_t>* sea = nullptr);

io::Image8 rgbImage(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid);

} // namespace macchia
