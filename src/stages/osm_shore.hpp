#pragma once
// [sea] from = "osm": the extract's natural=coastline ways decide the sea
// where they cover the coast. OSM draws a coastline with the land on its left;
// the ways, burnt into the grid as barriers, split it into regions, and each
// region is land or sea by the side of the ways its cells lie on (seeds just
// left and right of every segment, the majority winning). A region no way
// borders keeps the DEM's answer; so do open ends the extract cut: no ring
// needs closing along its bounds. Sea cells are lowered under sea_level_m,
// land cells raised above it; then each sea cell beside land is set so that
// the sea-level crossing the coast is traced along falls where the ways pass
// between the cell centres: on Monaco at 30 m the coast lies a median 12 m
// from the ways (under half a cell; the DEM's own 89 m).
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

namespace macchia {

void applyOsmShore(const DemOptions& options, Georeferenced& geo);

} // namespace macchia
