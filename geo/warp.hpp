#pragma once
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "geo/progress.hpp"
#include "geo/raster_source.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace macchia::geo {

// Mode: the most frequent source value under a target cell (class maps when
// decimating); read at the source's resolution.
enum class Resampling { Nearest, Bilinear, Cubic, Mode };

// Resamples bands of `source` onto `target` (a grid of `frame`) with GDAL's
// warper. The pixel mapping is ours: target cell -> local metres -> lon/lat
// (GeographicLib, the project's one frame) -> the source CRS (PROJ) -> source
// pixel. Cells with no source data are NaN; nothing is filled here.
std::vector<Grid<float>> warpToLocal(const RasterSource& source, const std::vector<int>& bands,
                                     const LocalFrame& frame, const GridSpec& target,
                                     Resampling resampling, const ProgressFn& progress = {});

// 1 where a target cell's centre falls inside the source raster's own
// rectangle, 0 where the grid reaches past it (no data there to be nodata).
Grid<std::uint8_t> sourceFootprint(const RasterSource& source, const LocalFrame& frame,
                                   const GridSpec& target);

// Fills NaN holes of a grid with GDAL's inverse-distance FillNodata (32 cells
// around each hole), and what that leaves by pushPullFill; returns the number
// of cells filled. Throws when the grid has no valid cell at all.
std::size_t fillHoles(Grid<float>& grid, const char* what);

// Fills every NaN of a grid that has at least one value: a pyramid of averages
// of the valid cells, pushed back down bilinearly into the holes. O(cells).
void pushPullFill(Grid<float>& grid);

} // namespace macchia::geo
