#include "geo/raster_source.hpp"
#include "io/image_file.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <functional>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const fs::path& sampleBuild() {
  return test::sampleBundle();
}

// Timings are the only thing allowed to differ: every "seconds" key, and the
// stage list (which says what was reused).
nlohmann::json withoutTimings(nlohmann::json j) {
  j.erase("stages");
  std::function<void(nlohmann::json&)> strip = [&](nlohmann::json& v) {
    if (!v.is_object()) return;
    v.erase("seconds");
    for (auto& [k, child] : v.items())
      strip(child);
  };
  strip(j);
  return j;
}
} // namespace

TEST(Build, writesTheBundleAndEveryGeoTiffHasItsCrs) {
  for (const char* f : {"dem_local.tif", "slope.tif", "aspect.tif", "image_local.tif",
                        "hillshade.png", "report.json"})
    EXPECT_TRUE(fs::exists(sampleBuild() / f)) << f;
  geo::initGdal();
  for (const char* f : {"dem_local.tif", "slope.tif", "aspect.tif", "image_local.tif", "albedo.tif",
                        "sky_view.tif"}) {
    GDALDataset* ds = GDALDataset::Open((sampleBuild() / f).c_str(), GDAL_OF_RASTER);
    ASSERT_TRUE(ds) << f;
    ASSERT_TRUE(ds->GetSpatialRef()) << f;
    EXPECT_TRUE(ds->GetSpatialRef()->IsProjected()) << f;
    GDALClose(ds);
  }
  // GDAL places the local DEM exactly over the source image.
  const geo::RasterSource dem = geo::RasterSource::open((sampleBuild() / "dem_local.tif").string());
  const geo::RasterSource img =
      geo::RasterSource::open((test::sampleDir() / "landsat8_rgb.tif").string());
  EXPECT_LT(dem.boundsLonLat().west, img.boundsLonLat().west + 1e-6);
  EXPECT_GT(dem.boundsLonLat().east, img.boundsLonLat().east - 1e-6);
  EXPECT_NEAR(dem.boundsLonLat().west, img.boundsLonLat().west, 3e-4); // within a cell
  EXPECT_EQ(img.bandCount(), 3);
  const geo::RasterSource local =
      geo::RasterSource::open((sampleBuild() / "image_local.tif").string());
  EXPECT_EQ(local.bandCount(), 4); // RGB + alpha mask of the nodata wedges
}

TEST(Build, reportCarriesTheContractKeys) {
  const auto j = nlohmann::json::parse(test::readFile(sampleBuild() / "report.json"));
  EXPECT_EQ(j["seed"], 20160527);
  for (const char* k :
       {"origin_lat", "origin_lon", "cell_m", "width", "height", "crs", "extent_lonlat"})
    EXPECT_TRUE(j["frame"].contains(k)) << k;
  for (const char* k :
       {"min_m", "max_m", "nodata_sea_cells", "nodata_filled", "outside_cells", "sources"})
    EXPECT_TRUE(j["dem"].contains(k)) << k;
  ASSERT_TRUE(j["warnings"].is_array());
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"]; // the sample has no hole
  EXPECT_EQ(j["dem"]["sources"].size(), 2u);
  EXPECT_TRUE(j["stages"]["georeference"].contains("seconds"));
  EXPECT_EQ(j["frame"]["extent_lonlat"].size(), 4u);
}

// A build without the cache computes every stage: it must match the fixture's
// bundle (built through the stage cache) byte for byte, and show progress for
// every stage (stderr is not a terminal here: one line per stage as it
// starts), in pipeline order.
TEST(Build, sameSceneGivesByteIdenticalOutputsAndShowsEveryStage) {
  const fs::path again = test::freshDir("build_b") / "haifa";
  const auto r = test::runMacchia({"build", test::sampleScene().string(), "-o", again.string(),
                                   "--no-cache", "--inventory", "csv,geojson"}); // as the fixture
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::size_t at = 0;
  for (const char* stage :
       {"georeference", "classify", "sky", "coast", "texture", "scatter", "mesh", "write"}) {
    const std::size_t p = r.err.find("  " + std::string(stage) + " ...\n", at);
    ASSERT_NE(p, std::string::npos) << stage << " in:\n" << r.err;
    at = p + 1;
  }
  std::size_t compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(sampleBuild())) {
    if (e.is_directory()) continue;
    const std::string name = fs::relative(e.path(), sampleBuild()).string();
    const fs::path other = again / name;
    ASSERT_TRUE(fs::exists(other)) << name;
    if (name == "report.json") {
      EXPECT_EQ(withoutTimings(nlohmann::json::parse(test::readFile(e.path()))),
                withoutTimings(nlohmann::json::parse(test::readFile(other))));
    } else {
      EXPECT_EQ(test::readFile(e.path()), test::readFile(other)) << name << " differs";
    }
    ++compared;
  }
  EXPECT_GE(compared, 25u);
}

// classes.tif's class names reach GDAL (and so QGIS): its PAM side file
// carries them, read by GDAL with PAM on, as gdalinfo runs.
TEST(Build, classesTifNamesItsClassesToGdal) {
  ASSERT_TRUE(fs::exists(sampleBuild() / "classes.tif.aux.xml"));
  geo::initGdal();
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", "YES");
  GDALDataset* ds = GDALDataset::Open((sampleBuild() / "classes.tif").c_str(), GDAL_OF_RASTER);
  ASSERT_TRUE(ds);
  ds->GetRasterBand(1)->GetMetadata(); // GTiff loads PAM on first metadata access, as gdalinfo
  char** names = ds->GetRasterBand(1)->GetCategoryNames();
  std::vector<std::string> got;
  for (char** n = names; n && *n; ++n)
    got.emplace_back(*n);
  GDALClose(ds);
  CPLSetThreadLocalConfigOption("GDAL_PAM_ENABLED", nullptr);
  const auto j = nlohmann::json::parse(test::readFile(sampleBuild() / "report.json"));
  EXPECT_EQ(got.front(), "deep_sea"); // index 0, the scene's first class
  std::vector<std::string> want;
  for (const auto& [name, share] : j["classes"].items())
    want.push_back(name);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want); // json sorts its keys
}

// The preview's land is tinted by height (green plain, olive hills, brown tops),
// not grey: the tint follows the height above the sea.
TEST(Build, hillshadeTintsTheLandByHeight) {
  const io::Image8 img = io::readImage8((sampleBuild() / "hillshade.png").string());
  double chroma = 0;
  std::size_t land = 0;
  for (std::size_t i = 0; i + 2 < img.pixels.size(); i += 3) {
    const int r = img.pixels[i], g = img.pixels[i + 1], b = img.pixels[i + 2];
    if (r == 38 && g == 92 && b == 148) continue; // sea blue
    chroma += std::max({r, g, b}) - std::min({r, g, b});
    ++land;
  }
  ASSERT_GT(land, img.pixels.size() / 3 / 3);
  EXPECT_GT(chroma / double(land), 25.0) << "the land is grey";
}

TEST(Build, leavesNoStagingFolderBehind) {
  for (const auto& e : fs::directory_iterator(sampleBuild().parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(Info, describesTheSrtmTile) {
  const auto r = test::runMacchia(
      {"info", "--json", (test::sampleDir() / "srtm3_tiles/N32E035.hgt").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["width"], 1201);
  EXPECT_EQ(j["epsg"], 4326);
  EXPECT_EQ(j["bands"][0]["nodata_count"], 5); // the 5 voids PROVENANCE.md reports
  EXPECT_EQ(j["bands"][0]["min"], -370);
  EXPECT_EQ(j["bands"][0]["max"], 1243);
}

TEST(Build, theLightIsTheSunOfTheImagesAcquisition) {
  const auto j = nlohmann::json::parse(test::readFile(sampleBuild() / "report.json"));
  const auto& l = j.at("light");
  EXPECT_EQ(l.at("source"), "image.acquired");
  EXPECT_EQ(l.at("datetime_utc"), "2020-06-05T08:12:00Z");
  // 10:12 mean solar time in early June at 32.8° N: high in the east-south-east.
  EXPECT_NEAR(l.at("sun_azimuth_deg").get<double>(), 113, 3);
  EXPECT_NEAR(l.at("sun_elevation_deg").get<double>(), 68.5, 1.5);
  const auto& a = j.at("splat").at("albedo");
  EXPECT_EQ(a.at("file"), "albedo.png");
  EXPECT_DOUBLE_EQ(a.at("acquisition_sun_azimuth_deg").get<double>(),
                   l.at("sun_azimuth_deg").get<double>());
}

// --until stops after a stage and writes what there is: a partial bundle,
// marked as such, that GIS reads and the renderers refuse by name.
TEST(Build, untilCoastWritesAPartialBundleThatTheRendererRefusesByName) {
  const fs::path dir = test::freshDir("build_until");
  const fs::path scene = test::writeSampleScene(dir / "scene", false);
  const auto r = test::runMacchia({"build", scene.string(), "-o", (dir / "out").string(), "--until",
                                   "coast", "-q", "--no-cache"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out" / "report.json"));
  EXPECT_EQ(j["partial"]["until"], "coast");
  EXPECT_EQ(j["partial"]["stages"].dump(), R"(["georeference","classify","dem","coast","write"])");
  for (const char* f : {"dem_local.tif", "classes.png", "sea_mask.tif", "water_mask.tif",
                        "coast.geojson", "coast.png", "hillshade.png"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  for (const char* f : {"terrain.glb", "plants.gpkg", "splat_0.png", "sky_view.tif", "scene.glb"})
    EXPECT_FALSE(fs::exists(dir / "out" / f)) << f;
  EXPECT_FALSE(j.contains("mesh"));
  const auto render =
      test::runMacchia({"render", (dir / "out").string(), "-o", (dir / "shot.png").string()});
  EXPECT_EQ(render.exitCode, 2);
  EXPECT_NE(render.err.find("partial bundle (macchia build --until coast)"), std::string::npos)
      << render.err;
  const auto bad = test::runMacchia(
      {"build", scene.string(), "-o", (dir / "x").string(), "--until", "coastline"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
}
