#pragma once
#include "stages/town.hpp"
#include "town/roads.hpp"
// The files each stage adds to the bundle (docs/report.md lists them).
#include "classify/coast.hpp"
#include "io/image_file.hpp"
#include "io/output_bundle.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/sky_view.hpp"
#include "stages/texturing.hpp"

#include <memory>
#include <optional>
#include <tbb/task_group.h>
#include <utility>
#include <vector>

namespace macchia {

// Output files written side by side: a PNG is one zlib stream (one core) and
// GDAL compresses one GeoTIFF's strips on 1.4 of 2 cores, so one file at a
// time left a core idle. Writers claim their paths on the calling thread, in
// order (the bundle's file list stays the same), then queue the writing;
// wait() rethrows the first error. The destructor waits too: no job outlives
// what it writes from.
class ConcurrentWrites {
public:
  ConcurrentWrites() = default;
  ConcurrentWrites(const ConcurrentWrites&) = delete;
  ConcurrentWrites& operator=(const ConcurrentWrites&) = delete;
  ~ConcurrentWrites();
  template <class F> void run(F&& job) { jobs_.run(std::forward<F>(job)); }
  void wait() { jobs_.wait(); }

private:
  tbb::task_group jobs_;
};

// The shaded relief over the sea mask (reliefPreview) that hillshade.png and,
// without an image, coast.png are drawn on: the hillshade made once, the
// picture once per sea level it is tinted from (hillshade.png's is
// sea_level_m, coast.png's 0 m: one picture for both only when those agree).
// Called on the writers' thread; the pictures are shared read-only by jobs.
class ReliefPictures {
public:
  ReliefPictures(const Georeferenced& geo, const classify::Coast& coast);
  ~ReliefPictures();
  std::shared_ptr<const io::Image8> at(double seaLevelM);

private:
  const Georeferenced& geo_;
  const classify::Coast& coast_;
  std::unique_ptr<geo::Grid<std::uint8_t>> shade_;
  std::vector<std::pair<double, std::shared_ptr<const io::Image8>>> made_;
};

void writeGeorefOutputs(io::OutputBundle& bundle, const Scene& scene, const Georeferenced& geo,
                        const SkyView* sky, ConcurrentWrites& writes, ReliefPictures& relief);
void writeClassOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Classification& c);
void writeCoastOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                       const classify::Coast& coast, const std::optional<Classification>& classes,
                       ConcurrentWrites& writes, ReliefPictures& relief);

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
// buildings.bin (the generated town's, for the renderer), footprints.bin
// (OSM's buildings with their meshes, when there are any) and
// buildings.geojson (both, in lon/lat, with storeys, heights, roof and
// colours, and each OSM building's id, for GIS).
void writeTownOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Town& town,
                      double storeyM, const std::vector<town::Footprint>* osm);
// roads.bin (OSM's streets with their meshes, for the renderer) and
// roads.geojson (their centre lines in lon/lat with the OSM id, class,
// width, surface, bridge and length, for GIS).
void writeRoadOutputs(io::OutputBundle& bundle, const Georeferenced& geo,
                      const std::vector<town::Road>& roads);
void writeMeshOutputs(io::OutputBundle& bundle, const Georeferenced& geo, const Meshing& m,
                      const std::optional<Texturing>& texturing);

} // namespace macchia
