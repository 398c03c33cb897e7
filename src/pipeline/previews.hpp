#pragma once
#include "geo/grid.hpp"
#include "io/image_file.hpp"

namespace macchia {

// Shaded relief for a quick look: hypsometric tint (sea blue at or below
// `seaLevelM`) multiplied by a hillshade.
io::Image8 reliefPreview(const geo::Grid<float>& elevationM, const geo::Grid<std::uint8_t>& shade,
                         double seaLevelM);

io::Image8 rgbImage(const geo::Grid<geo::Rgb8>& rgb, const geo::Grid<std::uint8_t>* valid);

} // namespace macchia
