// Georeferencing: load + mosaic + resample the full two-tile SRTM DEM
// (2401 x 1201 source cells, ~190 x 110 km) onto the local frame, then slope/aspect.
#include "geo/osm_extract.hpp"
#include "geo/raster_source.hpp"
#include "geo/terrain_params.hpp"
#include "scene/scene.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "stages/osm_buildings.hpp"
#include "stages/osm_roads.hpp"

#include <benchmark/benchmark.h>
#include <cmath>
#include <filesystem>
#include <gdal_utils.h>
#include <ogr_spatialref.h>

namespace {

macchia::Scene fullDemScene(macchia::geo::Projection projection) {
  macchia::Scene s;
  s.file = std::string(MACCHIA_SAMPLES) + "/haifa_carmel/bench.toml";
  s.dir = std::string(MACCHIA_SAMPLES) + "/haifa_carmel";
  macchia::RasterInput dem;
  for (const char* t : {"srtm3_tiles/N32E034.hgt", "srtm3_tiles/N32E035.hgt"}) {
    dem.paths.push_back(s.dir / t);
    dem.pathsAsWritten.push_back(t);
  }
  dem.bands = {1};
  dem.options.what = "bench dem";
  s.georeference.dem = dem;
  s.georeference.frame.projection = projection;
  return s; // cell size: the DEM's own finer spacing (~78 m)
}

void georeferenceFullDem(benchmark::State& state) {
  const macchia::Scene scene =
      fullDemScene(state.range(0) ? macchia::geo::Projection::Utm : macchia::geo::Projection::Enu);
  std::size_t cells = 0;
  for (auto _ : state) {
    macchia::Georeferencer g(scene.georeference); // open + mosaic + validate
    macchia::Georeferenced out = g.run();
    macchia::resolveDem(scene.dem, out, std::nullopt);
    cells = out.elevationM.values().size();
    benchmark::DoNotOptimize(out.terrain.slopeDeg.values().data());
  }
  state.counters["cells"] = double(cells);
  state.counters["Mcells/s"] =
      benchmark::Counter(double(cells) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
  state.SetLabel(state.range(0) ? "utm" : "enu");
}
BENCHMARK(georeferenceFullDem)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// A DEM of 150,000 x 150,000 pixels over the sample's extent (~5 cm cells: the
// sample's SRTM resampled by a VRT, real heights in every block) onto the
// sample's 30 m grid: the cost must follow the grid, not the file.
void georeferenceHugeVrt(benchmark::State& state) {
  namespace fs = std::filesystem;
  macchia::geo::initGdal();
  const fs::path dir = fs::path(MACCHIA_BENCH_OUT) / "huge_vrt";
  fs::create_directories(dir);
  std::vector<std::string> tiles;
  std::vector<const char*> names;
  for (const char* t : {"srtm3_tiles/N32E034.hgt", "srtm3_tiles/N32E035.hgt"})
    tiles.push_back(std::string(MACCHIA_SAMPLES) + "/haifa_carmel/" + t);
  for (const auto& t : tiles)
    names.push_back(t.c_str());
  GDALDatasetH mosaic = GDALBuildVRT((dir / "tiles.vrt").c_str(), int(names.size()), nullptr,
                                     names.data(), nullptr, nullptr);
  const char* args[] = {"-of",    "VRT",     "-r",      "bilinear", "-projwin",
                        "34.939", "32.8453", "35.0233", "32.7788",  "-outsize",
                        "150000", "150000",  nullptr};
  GDALTranslateOptions* to = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
  GDALClose(GDALTranslate((dir / "fine.vrt").c_str(), mosaic, to, nullptr));
  GDALTranslateOptionsFree(to);
  GDALClose(mosaic);
  macchia::Scene s;
  s.file = dir / "bench.toml";
  s.dir = dir;
  macchia::RasterInput dem;
  dem.paths = {dir / "fine.vrt"};
  dem.pathsAsWritten = {"fine.vrt"};
  dem.bands = {1};
  dem.options.what = "bench dem";
  s.georeference.dem = dem;
  s.georeference.frame.cellM = 30.0;
  std::size_t cells = 0;
  for (auto _ : state) {
    macchia::Georeferencer g(s.georeference);
    macchia::Georeferenced out = g.run();
    macchia::resolveDem(s.dem, out, std::nullopt);
    cells = out.elevationM.values().size();
    benchmark::DoNotOptimize(out.terrain.slopeDeg.values().data());
  }
  state.counters["cells"] = double(cells);
  state.counters["source_pixels"] = 150000.0 * 150000.0;
}
BENCHMARK(georeferenceHugeVrt)->Unit(benchmark::kMillisecond);

// Issue 39: a single 150,000 x 150,000 Float32 GeoTIFF over the sample's
// extent (0.1 m pixels, 1024 x 1024 tiles, no overviews), every tile absent
// but a 3 x 3 block of them at 100 m (sparse: 22,491 of 22,500 tiles read as
// 0), onto the sample's 30 m grid. Absent tiles are never read.
void georeferenceSparseTiff(benchmark::State& state) {
  namespace fs = std::filesystem;
  macchia::geo::initGdal();
  const fs::path dir = fs::path(MACCHIA_BENCH_OUT) / "sparse_tiff";
  fs::create_directories(dir);
  const fs::path tif = dir / "sparse.tif";
  if (!fs::exists(tif)) {
    const char* options[] = {"TILED=YES",      "BLOCKXSIZE=1024", "BLOCKYSIZE=1024",
                             "SPARSE_OK=TRUE", "BIGTIFF=YES",     nullptr};
    GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), tif.c_str(), 150000, 150000, 1,
                                 GDT_Float32, const_cast<char**>(options));
    const double gt[6] = {34.939, (35.0233 - 34.939) / 150000,  0, 32.8453,
                          0,      -(32.8453 - 32.7788) / 150000};
    GDALSetGeoTransform(ds, const_cast<double*>(gt));
    OGRSpatialReference wgs;
    wgs.SetWellKnownGeogCS("WGS84");
    GDALSetSpatialRef(ds, OGRSpatialReference::ToHandle(&wgs));
    std::vector<float> block(1024 * 1024, 100.0f);
    for (int by = 72; by < 75; ++by)
      for (int bx = 72; bx < 75; ++bx)
        if (GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, bx * 1024, by * 1024, 1024, 1024,
                         block.data(), 1024, 1024, GDT_Float32, 0, 0) != CE_None)
          state.SkipWithError("cannot write the sparse GeoTIFF");
    GDALClose(ds);
  }
  macchia::GeoreferenceOptions o;
  macchia::RasterInput dem;
  dem.paths = {tif};
  dem.pathsAsWritten = {"sparse.tif"};
  dem.bands = {1};
  dem.options.what = "bench dem";
  o.dem = dem;
  o.frame.cellM = 30.0;
  std::size_t cells = 0;
  for (auto _ : state) {
    macchia::Georeferencer g(o);
    macchia::Georeferenced out = g.run();
    cells = out.elevationM.values().size();
    benchmark::DoNotOptimize(out.elevationM.values().data());
  }
  state.counters["cells"] = double(cells);
  state.counters["source_pixels"] = 150000.0 * 150000.0;
}
BENCHMARK(georeferenceSparseTiff)->Unit(benchmark::kMillisecond);

void slopeAspectOnly(benchmark::State& state) {
  macchia::geo::Grid<float> z(macchia::geo::GridSpec{2401, 1201, 0, 1201 * 80.0, 80.0});
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c)
      z(c, r) = float(100 * std::sin(c * 0.01) * std::cos(r * 0.013));
  for (auto _ : state) {
    auto t = macchia::geo::computeTerrainParams(z);
    benchmark::DoNotOptimize(t.slopeDeg.values().data());
  }
  state.counters["Mcells/s"] = benchmark::Counter(
      double(z.values().size()) * state.iterations() / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(slopeAspectOnly)->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();

// OpenStreetMap (issue 37): Monaco's extract (1.7 MB .osm.pbf, 23,281
// buildings) read, then the whole georeference stage with it (the extract
// read again, the DEM warped, the land use burnt into the 30 m class grid).
void osmReadMonaco(benchmark::State& state) {
  const std::string pbf = std::string(MACCHIA_SAMPLES) + "/monaco_osm/monaco.osm.pbf";
  std::size_t areas = 0;
  for (auto _ : state) {
    const macchia::geo::OsmExtract x = macchia::geo::readOsmExtract(pbf, "bench osm");
    areas = x.areas.size();
    benchmark::DoNotOptimize(x.lines.data());
  }
  state.counters["areas"] = double(areas);
}
BENCHMARK(osmReadMonaco)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void osmGeoreferenceMonaco(benchmark::State& state) {
  macchia::Scene s;
  s.dir = std::string(MACCHIA_SAMPLES) + "/monaco_osm";
  s.file = s.dir / "bench.toml";
  macchia::RasterInput dem;
  dem.paths = {s.dir / "dem_srtm3_monaco.tif"};
  dem.pathsAsWritten = {"dem_srtm3_monaco.tif"};
  dem.bands = {1};
  dem.options.what = "bench dem";
  s.georeference.dem = dem;
  s.georeference.frame.cellM = 30.0;
  s.georeference.osm = macchia::OsmInput{s.dir / "monaco.osm.pbf", "monaco.osm.pbf"};
  std::size_t cells = 0;
  for (auto _ : state) {
    macchia::Georeferencer g(s.georeference);
    macchia::Georeferenced out = g.run();
    cells = out.osm->landuse.values().size();
    benchmark::DoNotOptimize(out.osm->landuse.values().data());
  }
  state.counters["class_cells"] = double(cells);
}
BENCHMARK(osmGeoreferenceMonaco)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Placing Monaco's OSM (issue 37), stage by stage after the georeference
// above: its 23,328 building polygons and 423 pools to footprints (tags,
// heights, roofs, colours, parts), standing them on the ground and meshing
// them (CGAL: triangulations, straight skeletons); its 2,903 highways to roads
// (clipped, widths, surfaces) and their ribbon meshes.
namespace {
const macchia::Georeferenced& monaco() {
  static const macchia::Georeferenced g = [] {
    macchia::GeoreferenceOptions o;
    const std::filesystem::path dir = std::string(MACCHIA_SAMPLES) + "/monaco_osm";
    macchia::RasterInput dem;
    dem.paths = {dir / "dem_srtm3_monaco.tif"};
    dem.pathsAsWritten = {"dem_srtm3_monaco.tif"};
    dem.bands = {1};
    dem.options.what = "bench dem";
    o.dem = dem;
    o.osm = macchia::OsmInput{dir / "monaco.osm.pbf", "monaco.osm.pbf"};
    macchia::Georeferencer r(o);
    macchia::Georeferenced out = r.run();
    for (float& v : out.elevationM.values())
      if (!std::isfinite(v)) v = 0; // the sample's few voids: the benchmark needs no fill
    return out;
  }();
  return g;
}
} // namespace

void osmBuildingsMonaco(benchmark::State& state) {
  const macchia::Georeferenced& g = monaco();
  std::size_t n = 0;
  for (auto _ : state) {
    macchia::OsmBuildings b = macchia::osmBuildings(*g.osm, {}, g.elevationM.spec().cellM);
    n = b.footprints.size();
    benchmark::DoNotOptimize(b.footprints.data());
  }
  state.counters["footprints"] = double(n);
}
BENCHMARK(osmBuildingsMonaco)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void osmBuildingsStandAndMeshMonaco(benchmark::State& state) {
  const macchia::Georeferenced& g = monaco();
  const macchia::geo::DemSurface ground(g.elevationM, 0.5);
  const macchia::OsmBuildings laid = macchia::osmBuildings(*g.osm, {}, g.elevationM.spec().cellM);
  std::size_t triangles = 0;
  for (auto _ : state) {
    macchia::OsmBuildings b = laid;
    macchia::standFootprintsOnGround(b, ground);
    triangles = 0;
    for (const auto& f : b.footprints)
      triangles += f.indices.size() / 3;
  }
  state.counters["triangles"] = double(triangles);
}
BENCHMARK(osmBuildingsStandAndMeshMonaco)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void osmRoadsMonaco(benchmark::State& state) {
  const macchia::Georeferenced& g = monaco();
  const macchia::geo::DemSurface ground(g.elevationM, 0.5);
  std::size_t n = 0;
  for (auto _ : state) {
    macchia::OsmRoads r = macchia::osmRoads(*g.osm, g.elevationM.spec());
    macchia::meshRoads(r, ground);
    n = r.roads.size();
    benchmark::DoNotOptimize(r.roads.data());
  }
  state.counters["roads"] = double(n);
}
BENCHMARK(osmRoadsMonaco)->Unit(benchmark::kMillisecond)->MinTime(2.0);
