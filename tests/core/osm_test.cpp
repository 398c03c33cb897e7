// OpenStreetMap in the scene (issue 37), checked against the extract read
// apart (OGR straight from the file, GDAL's own configuration): Monaco's land
// use as the class map, the frame as the overlap of the DEM and the
// extract, the coastline ways as the reference shoreline; on the sample, a
// fixture's areas as the forest's training labels.
#include "scene/preset.hpp"
#include "support/dem_edit.hpp"
#include "support/osm_support.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

fs::path monacoDir() {
  return test::sourceDir() / "data_samples/monaco_osm";
}

// dir/s.toml: the sample's DEM at 30 m with a fixture of tests/data/osm.
void writeSampleDemScene(const fs::path& dir, const std::string& fixture) {
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n[osm]\npath = \"" +
                                      (test::sourceDir() / "tests/data/osm" / fixture).string() +
                                      "\"\n[frame]\ncell_m = 30\n");
}

} // namespace

// Every cell's class is the class of the smallest tagged area holding its
// centre (the built-in table's), on >= 95 % of the tagged areas' cells.
TEST(Osm, monacosLandUseIsTheClassMapAndTheFrameItsOverlap) {
  const fs::path dir = test::freshDir("osm_monaco");
  test::writeFile(dir / "s.toml",
                  "[scene]\nname = \"Monaco\"\n[dem]\npath = \"" +
                      (monacoDir() / "dem_srtm3_monaco.tif").string() + "\"\n[osm]\npath = \"" +
                      (monacoDir() / "monaco.osm.pbf").string() + "\"\n[frame]\ncell_m = 30\n");
  const auto r = test::runMacchia(
      {"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q", "--until", "coast"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::ordered_json::parse(test::readFile(dir / "out/report.json"));
  EXPECT_EQ(j["classify"]["method"], "osm");
  // The frame: inside the extract's bounds (the DEM reaches beyond them).
  const auto& e = j["frame"]["extent_lonlat"];
  EXPECT_NEAR(e[0].get<double>(), 7.349, 1e-3);
  EXPECT_NEAR(e[2].get<double>(), 7.491, 1e-3);
  EXPECT_NEAR(e[3].get<double>(), 43.770, 1e-3);
  EXPECT_GE(j["osm"]["landuse_areas"].get<int>(), 23000);
  EXPECT_EQ(j["coast"]["reference_shoreline"]["source"], "osm natural=coastline");

  const test::ByteRaster g = test::readByteRaster(dir / "out/classes.tif");
  // The class names in index order (report.json classes; the tests run with
  // GDAL's .aux.xml files off).
  std::map<std::string, int> classIndex;
  for (const auto& [name, share] : j["classes"].items())
    classIndex[name] = int(classIndex.size());
  const toml::table table = scene::osmLanduseTable();
  auto classOfTag = [&](const std::string& tag) -> int {
    const toml::array* a = table["tags"][tag].as_array();
    if (!a) return -1;
    const auto it = classIndex.find(a->get(0)->value_or(std::string()));
    return it == classIndex.end() ? -1 : it->second;
  };

  // The extract apart, with GDAL's own osmconf.ini (quiet: the extract's edge
  // leaves rings GDAL warns of).
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const std::unique_ptr<GDALDataset> ds = test::openExtract(test::monacoExtract());
  OGRSpatialReference ll;
  ll.importFromEPSG(4326);
  ll.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> toGrid(
      OGRCreateCoordinateTransformation(&ll, &g.srs));
  ASSERT_TRUE(toGrid);
  std::vector<double> bestArea(g.v.size(), 1e300);
  std::vector<int> expected(g.v.size(), -1);
  OGRLayer* layer = ds->GetLayerByName("multipolygons");
  std::size_t failed = 0, transformed = 0;
  for (auto& f : *layer) {
    std::string tag;
    for (const char* key : {"natural", "landuse", "leisure"}) {
      const int i = f->GetFieldIndex(key);
      if (i >= 0 && f->IsFieldSetAndNotNull(i)) {
        tag = std::string(key) + "=" + f->GetFieldAsString(i);
        break;
      }
    }
    if (tag.empty()) {
      const int b = f->GetFieldIndex("building");
      if (b >= 0 && f->IsFieldSetAndNotNull(b)) tag = "building";
    }
    const int cls = tag.empty() ? -1 : classOfTag(tag);
    // An area whose tag has no class still hides larger areas' cells.
    if (tag.empty() || !f->GetGeometryRef()) continue;
    std::unique_ptr<OGRGeometry> geom(f->GetGeometryRef()->clone());
    if (geom->transform(toGrid.get()) != OGRERR_NONE) {
      ++failed;
      continue;
    }
    const double area = geom->toMultiPolygon()->get_Area();
    ++transformed;
    if (area <= 0) continue;
    OGREnvelope env;
    geom->getEnvelope(&env);

    const int c0 = std::max(0, int(std::floor((env.MinX - g.gt[0]) / g.gt[1])));
    const int c1 = std::min(g.w - 1, int(std::ceil((env.MaxX - g.gt[0]) / g.gt[1])));
    const int r0 = std::max(0, int(std::floor((env.MaxY - g.gt[3]) / g.gt[5])));
    const int r1 = std::min(g.h - 1, int(std::ceil((env.MinY - g.gt[3]) / g.gt[5])));
    for (int rr = r0; rr <= r1; ++rr)
      for (int cc = c0; cc <= c1; ++cc) {
        const std::size_t i = std::size_t(rr) * g.w + cc;
        if (area >= bestArea[i]) continue;
        OGRPoint p(g.gt[0] + (cc + 0.5) * g.gt[1], g.gt[3] + (rr + 0.5) * g.gt[5]);
        if (!geom->Contains(&p)) continue;
        bestArea[i] = area;
        expected[i] = cls;
      }
  }
  CPLPopErrorHandler();
  std::size_t cells = 0, held = 0;
  for (std::size_t i = 0; i < g.v.size(); ++i)
    if (expected[i] >= 0) ++cells, held += g.v[i] == expected[i];
  std::printf("areas transformed %zu, failed %zu\n", transformed, failed);
  std::printf("tagged cells %zu, holding their area's class %zu (%.2f %%)\n", cells, held,
              100.0 * double(held) / double(cells));
  EXPECT_GT(cells, 10000u);
  EXPECT_GE(double(held), 0.95 * double(cells));
}

// The sample with a fixture of tagged areas: the forest trained on them
// (training_from = "osm"), its agreement with them under spatial folds in the
// report, and the fixture's coastline way as the reference shoreline.
TEST(Osm, trainingFromOsmTrainsTheForestOnTaggedAreas) {
  const fs::path dir = test::freshDir("osm_training");
  const fs::path s = test::sampleDir();
  test::writeFile(
      dir / "s.toml",
      "[scene]\nseed = 5\n[dem]\npaths = [\"" + (s / "srtm3_tiles/N32E034.hgt").string() +
          "\", \"" + (s / "srtm3_tiles/N32E035.hgt").string() + "\"]\n[image]\npath = \"" +
          (s / "landsat8_rgb.tif").string() + "\"\n[osm]\npath = \"" +
          (test::sourceDir() / "tests/data/osm/haifa_landuse.osm").string() +
          "\"\n[classify]\nmethod = \"trained\"\ntraining_from = \"osm\"\n[frame]\ncell_m = 30\n");
  const auto r = test::runMacchia(
      {"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q", "--until", "coast"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  const auto& c = j["classify"];
  EXPECT_EQ(c["training_from"], "osm");
  EXPECT_GT(c["training_pixels"]["pine_oak_woodland"].get<int>(), 100);
  EXPECT_GT(c["training_pixels"]["built_up"].get<int>(), 100);
  EXPECT_GT(c["training_pixels"]["green_grass"].get<int>(), 10); // the park, inside the district
  EXPECT_EQ(c["accuracy"]["method"], "spatial_cv");
  std::printf("spatial CV agreement with the tagged areas: %.3f\n",
              c["accuracy"]["overall"].get<double>());
  EXPECT_GT(c["accuracy"]["overall"].get<double>(), 0.5);
  EXPECT_EQ(j["osm"]["coastline_ways"], 1);
  EXPECT_EQ(j["coast"]["reference_shoreline"]["source"], "osm natural=coastline");
}

TEST(Osm, badOsmInputIsNamed) {
  EXPECT_NE(test::sceneErrorOnSampleDem("[classify]\nmethod = \"osm\"\n", "osm_none")
                .find("needs an [osm] extract"),
            std::string::npos);
  EXPECT_NE(test::sceneErrorOnSampleDem("[osm]\npath = \"" +
                                            (monacoDir() / "monaco.osm.pbf").string() +
                                            "\"\n[osm.classes]\n\"landuse=forest\" = \"nope\"\n",
                                        "osm_bad_class")
                .find("no class is named \"nope\""),
            std::string::npos);
  // Monaco's extract does not overlap Haifa.
  const fs::path dir = test::freshDir("osm_apart");
  const fs::path s = test::sampleDir();
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" + (s / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n[osm]\npath = \"" +
                                      (monacoDir() / "monaco.osm.pbf").string() + "\"\n");
  const auto r =
      test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("osm.path"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
}

// A DEM whose CRS names only an ellipsoid, under a WGS 84 extract: a warning
// naming the datum and assign_crs; assign_crs replaces it (no warning); crs on
// a file with a CRS is refused.
TEST(Osm, aRasterWithNoDatumUnderOsmIsWarnedOfAndAssignCrsReplacesIt) {
  const fs::path dir = test::freshDir("osm_datum");
  test::EditableDem d = test::readDem(monacoDir() / "dem_srtm3_monaco.tif");
  OGRSpatialReference intl;
  ASSERT_EQ(intl.importFromProj4("+proj=longlat +ellps=intl +no_defs"), OGRERR_NONE);
  char* wkt = nullptr;
  ASSERT_EQ(intl.exportToWkt(&wkt), OGRERR_NONE);
  d.wkt = wkt;
  CPLFree(wkt);
  test::writeDem(d, dir / "nodatum.tif");
  const std::string osm = "[osm]\npath = \"" + (monacoDir() / "monaco.osm.pbf").string() + "\"\n";
  auto build = [&](const std::string& demExtra) {
    test::writeFile(dir / "s.toml", "[dem]\npath = \"nodatum.tif\"\n" + demExtra + osm);
    return test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q",
                             "--until", "coast", "--force"});
  };
  auto r = build("");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("names no datum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dem.assign_crs"), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  bool warned = false;
  for (const auto& w : j["warnings"])
    warned = warned || w.get<std::string>().find("names no datum") != std::string::npos;
  EXPECT_TRUE(warned);
  r = build("assign_crs = \"EPSG:4230\"\n");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find("names no datum"), std::string::npos) << r.err;
  r = build("crs = \"EPSG:4230\"\n");
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("has a CRS of its own"), std::string::npos) << r.err;
  // init says the same.
  r = test::runMacchia({"init", (dir / "init").string(), "--dem", (dir / "nodatum.tif").string(),
                        "--osm", (monacoDir() / "monaco.osm.pbf").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("names no datum"), std::string::npos) << r.out;
}

// Tagged water where the DEM has no flat: a lake at the DEM's median height
// under it, its bed carved, in water_mask.tif and report.json water.lakes.
TEST(Osm, taggedWaterIsALakeAtItsLevel) {
  const fs::path dir = test::freshDir("osm_water");
  writeSampleDemScene(dir, "haifa_reservoir.osm");
  const auto r = test::runMacchia(
      {"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "-q", "--until", "coast"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  const nlohmann::json* lake = nullptr;
  for (const auto& l : j["water"]["lakes"]["items"])
    if (l["source"] == "osm") lake = &l;
  ASSERT_TRUE(lake) << j["water"].dump();
  // The outline: 0.003° of latitude by 0.004° of longitude at 32.8° N.
  const double outlineKm2 = 0.003 * 111.0 * 0.004 * 111.3 * std::cos(32.7965 * M_PI / 180.0);
  std::printf("lake %s; the outline %.3f km²\n", lake->dump().c_str(), outlineKm2);
  EXPECT_NEAR((*lake)["area_km2"].get<double>(), outlineKm2, 0.25 * outlineKm2);
  EXPECT_GT((*lake)["level_m"].get<double>(), 50.0); // on the Carmel, far above the sea
  EXPECT_NEAR((*lake)["lon"].get<double>(), 34.997, 0.001);
  EXPECT_NEAR((*lake)["lat"].get<double>(), 32.7965, 0.001);
}

namespace {

struct InventoryPlant {
  std::string species, kind;
  double lon = 0, lat = 0;
};

std::vector<InventoryPlant> readPlantsCsv(const fs::path& csv) {
  std::istringstream in(test::readFile(csv));
  std::string line;
  std::getline(in, line); // header: species,kind,x_m,y_m,z_m,lon,lat,...
  std::vector<InventoryPlant> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');)
      f.push_back(cell);
    if (f.size() < 7) continue;
    out.push_back({f[0], f[1], std::stod(f[5]), std::stod(f[6])});
  }
  return out;
}

// The plant nearest a lon/lat and its distance in metres.
std::pair<const InventoryPlant*, double> nearest(const std::vector<InventoryPlant>& plants,
                                                 double lon, double lat) {
  const InventoryPlant* best = nullptr;
  double d = 1e300;
  for (const auto& p : plants) {
    const double e = (p.lon - lon) * 111320.0 * std::cos(lat * M_PI / 180.0);
    const double n = (p.lat - lat) * 110540.0;
    if (const double h = std::hypot(e, n); h < d) d = h, best = &p;
  }
  return {best, d};
}

} // namespace

// The second sample, data_samples/monaco_osm/scene.toml (written by `macchia
// init` with --osm), built whole: its town on OSM's built land, and Monaco's
// 212 natural=tree nodes (read apart with OGR) standing as trees where they
// are (but those a generated building took), the other plants round them.
TEST(Osm, theMonacoSampleBuildsWithItsTaggedTreesWhereTheyAre) {
  const fs::path out = test::monacoBundle();
  const auto j = nlohmann::json::parse(test::readFile(out / "report.json"));
  EXPECT_EQ(j["classify"]["method"], "osm");
  EXPECT_GT(j["classes"]["built_up"].get<double>(), 0.1);
  EXPECT_GT(j["classes"]["pine_oak_woodland"].get<double>(), 0.1);
  EXPECT_GT(j["buildings"]["count"].get<double>(), 1000);
  EXPECT_GT(j["scatter"]["density"]["Pinus halepensis"]["placed"].get<double>(), 1000);
  EXPECT_NEAR(j["coast"]["land_area_km2"].get<double>(), 45.4, 2.0);
  for (const char* f : {"scene.glb", "terrain.glb", "classes.tif", "buildings.geojson"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // Monaco's tagged water is garden ponds and pools of at most 0.08 ha: no lake.
  for (const auto& l : j["water"]["lakes"]["items"])
    EXPECT_NE(l["source"], "osm") << l.dump();
  EXPECT_EQ(j["scatter"]["osm_trees"]["tagged"], 212);
  EXPECT_EQ(j["scatter"]["osm_trees"]["placed"], 212);
  std::vector<InventoryPlant> trees;
  for (auto& p : readPlantsCsv(out / "plants.csv"))
    if (p.kind == "tree") trees.push_back(std::move(p));
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  const std::unique_ptr<GDALDataset> ds = test::openExtract(test::monacoExtract());
  std::size_t tagged = 0, standing = 0;
  for (auto& f : *ds->GetLayerByName("points")) {
    const int k = f->GetFieldIndex("other_tags");
    if (k < 0 || !f->IsFieldSetAndNotNull(k) ||
        std::string(f->GetFieldAsString(k)).find("\"natural\"=>\"tree\"") == std::string::npos)
      continue;
    const OGRPoint* p = f->GetGeometryRef()->toPoint();
    ++tagged;
    standing += nearest(trees, p->getX(), p->getY()).second < 0.5;
  }
  CPLPopErrorHandler();
  std::printf("tagged trees %zu, a tree within 0.5 m of %zu\n", tagged, standing);
  EXPECT_EQ(tagged, 212u);
  EXPECT_GE(double(standing), 0.95 * double(tagged));
}

// A fixture's trees: the species its tags name (species, genus, leaf type),
// a tree row every 8 m.
TEST(Osm, taggedTreesAreTheSpeciesTheirTagsName) {
  const fs::path dir = test::freshDir("osm_trees_fixture");
  writeSampleDemScene(dir, "haifa_trees.osm");
  const auto r = test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string(),
                                   "-q", "--inventory", "csv"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto plants = readPlantsCsv(dir / "out/plants.csv");
  auto at = [&](double lon, double lat) {
    const auto [p, d] = nearest(plants, lon, lat);
    EXPECT_LT(d, 0.5) << lon << " " << lat;
    return p ? p->species : std::string();
  };
  EXPECT_EQ(at(34.9950, 32.7940), "Pinus halepensis");
  EXPECT_EQ(at(34.9960, 32.7945), "Quercus ilex");
  // The row: 0.0008° of longitude (75 m) at 8 m: 11 trees, conifers.
  for (int i = 0; i <= 10; ++i)
    EXPECT_EQ(at(34.9930 + 0.0008 * i / 10.0, 32.7930), "Pinus halepensis") << i;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  EXPECT_EQ(j["scatter"]["osm_trees"]["tagged"], 13);
  EXPECT_EQ(j["scatter"]["osm_trees"]["by_species_tag"], 2);
}

// [sea] from = "osm": the coastline ways decide the sea. On Monaco the coast
// then follows them (the DEM's own lies a median 89 m off); on Monaco edited
// so that its sea stands 3 m above sea level (a DEM with no clear sea), the
// same land comes out.
TEST(Osm, theCoastlineWaysDecideTheSea) {
  const fs::path dir = test::freshDir("osm_shore");
  auto build = [&](const fs::path& dem, const std::string& name) {
    test::writeFile(dir / (name + ".toml"),
                    "[dem]\npath = \"" + dem.string() + "\"\n[osm]\npath = \"" +
                        (monacoDir() / "monaco.osm.pbf").string() +
                        "\"\n[sea]\nfrom = \"osm\"\n[frame]\ncell_m = 30\n");
    const auto r = test::runMacchia({"build", (dir / (name + ".toml")).string(), "-o",
                                     (dir / name).string(), "-q", "--until", "coast"});
    EXPECT_EQ(r.exitCode, 0) << r.err;
    return nlohmann::json::parse(test::readFile(dir / name / "report.json"));
  };
  const auto j = build(monacoDir() / "dem_srtm3_monaco.tif", "real");
  const auto& ref = j["coast"]["reference_shoreline"];
  std::printf("coast to the coastline ways: median %.1f m, p90 %.1f m (the DEM's own: %.1f, %.1f); "
              "land %.2f km²\n",
              ref["median_distance_m"].get<double>(), ref["p90_distance_m"].get<double>(),
              ref["dem_only_median_distance_m"].get<double>(),
              ref["dem_only_p90_distance_m"].get<double>(),
              j["coast"]["land_area_km2"].get<double>());
  EXPECT_EQ(j["coast"]["from"], "osm");
  EXPECT_LT(ref["median_distance_m"].get<double>(), 15.0); // half a 30 m cell
  EXPECT_LT(ref["median_distance_m"].get<double>(),
            0.25 * ref["dem_only_median_distance_m"].get<double>());

  // The sea raised to 3 m: the DEM alone sees no sea at all.
  test::EditableDem d = test::readDem(monacoDir() / "dem_srtm3_monaco.tif");
  for (float& z : d.z)
    if (z <= 0.0f && z != test::kEditNodata) z = 3.0f;
  const fs::path raised = test::writeDem(d, dir / "monaco_sea_at_3m.tif");
  const auto k = build(raised, "raised");
  const double land = k["coast"]["land_area_km2"].get<double>();
  const double truth = j["coast"]["land_area_km2"].get<double>();
  std::printf("sea at 3 m: land %.2f km² (the real DEM's with the ways: %.2f)\n", land, truth);
  EXPECT_NEAR(land, truth, 0.03 * truth);
  EXPECT_GT(k["coast"]["sea_fraction"].get<double>(), 0.3);
}
