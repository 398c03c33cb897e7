#pragma once
// The sky-view factor of the final DEM (sky_view.tif: the renderer's ambient
// light), as a stage of its own: it is the costliest terrain analysis (16
// horizons a cell; 9 s for the two SRTM tiles at 30 m on 2 cores), so it is cached and
// timed apart from the writing.
#include "stages/georeference.hpp"

namespace macchia {

struct SkyView {
  geo::Grid<std::uint8_t> open; // 255 = the whole sky (geo::skyView)
};

SkyView computeSkyView(const Georeferenced& geo);

} // namespace macchia
