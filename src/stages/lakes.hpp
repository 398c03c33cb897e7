#pragma once
// Inland water at its own level: lakes, reservoirs, salt pans, lagoons cut off
// from the sea (docs/scene.md [water]).
//
// Elevation models made from the air (SRTM, Copernicus GLO-30) write a water
// body as one flat level: a lake is a connected area of exactly one height,
// large (water.lake_min_area_m2), lying in a basin (nearly all of the cells
// around it stand higher; the outlet is a few). Flat land is not: an integer
// DEM's plateau on a plain or a terrace has lower cells beside it, and a
// quarry floor or a field is never one height to the centimetre. Where the
// image calls flat ground water over a large area, that is a lake too, at the
// DEM's level there. Flats at or near sea level that touch the scene edge,
// and the sea itself, are the sea rule's (a lagoon open to the sea is sea).
#include "geo/grid.hpp"
#include "geo/local_frame.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/lake.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

constexpr double kLakeBedDepthM = 1.0; // beds lie this far under their level
constexpr std::size_t kMaxLakes = 65000;

// Finds the lakes of the final DEM (holes resolved). `demSea`: cells already
// made sea (nodata sea), never a lake.
// `osm`: an extract's tagged water (natural=water, reservoirs, basins,
// pools) is a lake at the median height of the DEM under it, wherever the
// DEM did not find the water itself.
Lakes findLakes(const geo::Grid<float>& elevationM, const geo::Grid<std::uint8_t>& demSea,
                const DemOptions& options, const std::optional<Classification>& classes,
                const geo::LocalFrame& frame, const OsmLayer* osm = nullptr);

// Lowers each lake's cells kLakeBedDepthM under its level, so that its surface
// covers them as the sea's covers nodata sea.
void carveLakeBeds(geo::Grid<float>& elevationM, const Lakes& lakes);

} // namespace macchia
