#pragma once
// The high-cover plants as layers for people and GIS programs: plants.gpkg
// always (spatially indexed, compact), plants.csv and plants.geojson when
// asked for or when the scene is small (docs/report.md).
#include "geo/local_frame.hpp"
#include "geo/terrain_surface.hpp"
#include "scatter/plants.hpp"

#include <string>
#include <vector>

namespace macchia::exporting {

// The scatter stage gives its plants in region order, so neighbours stay
// together in every file.

// Layer "plants": species and kind as integer codes with GeoPackage coded
// domains (QGIS shows the names), height_m and radius_m (current sizes, Float32), age.
void writePlantsGeoPackage(const std::string& path, const std::vector<scatter::Plant>& plants,
                           const std::vector<scatter::SpeciesDef>& species,
                           const geo::LocalFrame& frame);

// plants.csv: one row per plant (header in docs/report.md); z_m on `ground`.
void writePlantsCsv(const std::string& path, const std::vector<scatter::Plant>& plants,
                    const std::vector<scatter::SpeciesDef>& species, const geo::LocalFrame& frame,
                    const geo::Grid<float>& elevationM, const geo::TerrainSurface& ground);

// plants.geojson: the same as RFC 7946 points with species, kind, height, radius, age.
void writePlantsGeoJson(const std::string& path, const std::vector<scatter::Plant>& plants,
                        const std::vector<scatter::SpeciesDef>& species,
                        const geo::LocalFrame& frame);

} // namespace macchia::exporting
