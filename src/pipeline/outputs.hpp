#pragma once
#include "stages/town.hpp"
// The files each stage adds to the bundle (docs/report.md lists them).
#include "classify/coast.hpp"
#include "io/output_bundle.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"

#include <optional>

namespace macchia {

void writeGeorefOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                        const SkyView& sky, const classify::Coast& coast);
void writeClassOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Classification& c);
void writeCoastOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                       const classify::Coast& coast, const std::optional<Classification>& classes);

void writeTexturingOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Texturing& t);

// Which plant inventories a build writes besides plants.gpkg.
struct InventoryFormats {
  bool csv = true, geojson = true;
};

// species.json, plants.bin, grass.bin, grass_regions.csv and the scatter plots;
// plants.bin's z is on `ground` (the drawn surface).
void writeScatterOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                         const classify::Coast& coast, const Scattering& sc,
                         const geo::TerrainSurface& ground);

// plants.gpkg, and plants.csv / plants.geojson as chosen (csv's z_m on
// `ground`, its elevation_m the DEM's). The paths are claimed in the bundle
// first (one thread), so the writing may run beside other writers.
struct InventoryPaths {
  std::string gpkg, csv, geojson; // empty: not written
};
InventoryPaths claimInventory(io::OutputBundle& bundle, const InventoryFormats& formats);
void writePlantInventory(const InventoryPaths& paths, const Scene& scene, const Georeferenced& geo,
                         const Scattering& sc, const geo::TerrainSurface& ground);

// terrain.glb, textured with the colour map when there is one.
// buildings.bin (the renderer's) and buildings.geojson (footprints in lon/lat,
// with storeys, heights, roof and wall colour, for GIS).
void writeTownOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Town& town,
                      double storeyM);
void writeMeshOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Meshing& m,
                      const std::optional<Texturing>& texturing);

} // namespace macchia
