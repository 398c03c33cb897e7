// `macchia init` (issue 36): a first scene from the inputs alone, then a build
// of it, on every real DEM the team has, each with its sea convention: the
// sample's SRTM tiles and Landsat image (sea at 0), Monaco's SRTM (sea at 0,
// voids), and Monaco edited so that its sea is nodata. The land each builds
// is the DEM's own land within 3 %.
#include "pipeline/init_scene.hpp"
#include "support/dem_edit.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

fs::path monacoDem() {
  return test::sourceDir() / "data_samples/monaco_osm/dem_srtm3_monaco.tif";
}

// Lines that are not comments or blank.
int keyLines(const std::string& text) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    const auto p = line.find_first_not_of(" \t");
    if (p != std::string::npos && line[p] != '#') ++n;
  }
  return n;
}

// The land of a DEM on the bundle's grid: cells above sea_level_m of its
// dem_local.tif, in km².
double demLandKm2(const fs::path& bundle, double seaLevelM) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open((bundle / "dem_local.tif").c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("no dem_local.tif in " + bundle.string());
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::vector<float> v(std::size_t(w) * h);
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    throw std::runtime_error("cannot read dem_local.tif");
  double gt[6];
  ds->GetGeoTransform(gt);
  std::size_t land = 0;
  for (float z : v)
    land += std::isfinite(z) && z > seaLevelM;
  return double(land) * std::abs(gt[1] * gt[5]) / 1e6;
}

nlohmann::json reportOf(const fs::path& bundle) {
  return nlohmann::json::parse(test::readFile(bundle / "report.json"));
}

struct Built {
  std::string initOut, sceneText;
  nlohmann::json report;
};

// init DIR ARGS..., then build DIR/scene.toml -o DIR/out [--until STAGE].
Built initAndBuild(const fs::path& dir, std::vector<std::string> args, const std::string& until) {
  std::vector<std::string> init = {"init", (dir / "scene").string()};
  init.insert(init.end(), args.begin(), args.end());
  const auto i = test::runMacchia(init);
  EXPECT_EQ(i.exitCode, 0) << i.err;
  Built b;
  b.initOut = i.out;
  b.sceneText = test::readFile(dir / "scene/scene.toml");
  std::vector<std::string> build = {"build",
                                    (dir / "scene/scene.toml").string(),
                                    "-o",
                                    (dir / "out").string(),
                                    "-q",
                                    "--cache-dir",
                                    (dir / "cache").string()};
  if (!until.empty()) build.insert(build.end(), {"--until", until});
  const auto r = test::runMacchia(build);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  b.report = reportOf(dir / "out");
  return b;
}

} // namespace

// The sample's own inputs: two SRTM tiles and the Landsat image.
TEST(Init, theSamplesInputsMakeASceneThatBuildsItsLand) {
  const fs::path dir = test::freshDir("init_sample");
  const fs::path s = test::sampleDir();
  const Built b = initAndBuild(dir,
                               {"--dem", (s / "srtm3_tiles/N32E034.hgt").string(),
                                (s / "srtm3_tiles/N32E035.hgt").string(), "--image",
                                (s / "landsat8_rgb.tif").string(), "--name", "Haifa"},
                               "");
  std::printf("%s\n%s", b.initOut.c_str(), b.sceneText.c_str());
  EXPECT_LE(keyLines(b.sceneText), 30);
  EXPECT_NE(b.initOut.find("sea at 0 m"), std::string::npos);
  EXPECT_NE(b.initOut.find("tuned on one Landsat image"), std::string::npos); // the HSV warning
  EXPECT_NE(b.initOut.find("acquisition time is not known"), std::string::npos);
  EXPECT_NE(b.sceneText.find("cell_m = 30"), std::string::npos);           // the image's spacing
  EXPECT_NE(b.sceneText.find("wavelengths_nm = [655"), std::string::npos); // Landsat 8 by name
  EXPECT_EQ(b.sceneText.find("acquired"), std::string::npos);
  const double land = b.report["coast"]["land_area_km2"].get<double>();
  const double truth = demLandKm2(dir / "out", 0.5);
  std::printf("land %.2f km², the DEM's %.2f km²\n", land, truth);
  EXPECT_NEAR(land, truth, 0.03 * truth);
  EXPECT_GT(b.report["scatter"]["density"].size(), 3u);
  EXPECT_TRUE(fs::exists(dir / "out/scene.glb"));
}

// Monaco's SRTM (no image): the terrain's classes, the sea at 0, its voids.
TEST(Init, monacosDemMakesASceneThatBuildsItsLand) {
  const fs::path dir = test::freshDir("init_monaco");
  const Built b = initAndBuild(dir, {"--dem", monacoDem().string(), "--name", "Monaco"}, "");
  std::printf("%s\n%s", b.initOut.c_str(), b.sceneText.c_str());
  EXPECT_LE(keyLines(b.sceneText), 30);
  EXPECT_NE(b.initOut.find("sea at 0 m"), std::string::npos);
  EXPECT_NE(b.initOut.find("nodata are voids"), std::string::npos);
  const double land = b.report["coast"]["land_area_km2"].get<double>();
  const double truth = demLandKm2(dir / "out", 0.5);
  std::printf("land %.2f km², the DEM's %.2f km²\n", land, truth);
  EXPECT_NEAR(land, truth, 0.03 * truth);
  // The terrain's zonation, not every species everywhere: woodland, maquis and grass.
  const auto& c = b.report["classes"];
  EXPECT_GT(c["pine_oak_woodland"].get<double>(), 0.1);
  EXPECT_GT(c["maquis"].get<double>(), 0.1);
  EXPECT_GT(c["dry_grass"].get<double>(), 0.02);
  EXPECT_GT(b.report["scatter"]["density"]["Pinus halepensis"]["placed"].get<double>(), 0);
}

// Monaco edited so that its sea is nodata (every cell at or under 0 m): init
// says so and sets nodata_is; the land is the original DEM's.
TEST(Init, aDemWithTheSeaAsNodataIsToldAndBuildsTheSameLand) {
  const fs::path dir = test::freshDir("init_monaco_nodata");
  test::EditableDem d = test::readDem(monacoDem());
  test::cutSea(d, 0.0f);
  const fs::path edited = test::writeDem(d, dir / "monaco_sea_nodata.tif");

  const Built b = initAndBuild(dir, {"--dem", edited.string()}, "coast");
  std::printf("%s\n%s", b.initOut.c_str(), b.sceneText.c_str());
  EXPECT_NE(b.initOut.find("sea as nodata"), std::string::npos);
  EXPECT_LE(keyLines(b.sceneText), 30);
  // The truth: the original DEM's land, on the same grid.
  const fs::path orig = dir / "orig";
  const auto r =
      test::runMacchia({"init", (orig / "scene").string(), "--dem", monacoDem().string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto o = test::runMacchia({"build", (orig / "scene/scene.toml").string(), "-o",
                                   (orig / "out").string(), "-q", "--until", "coast", "--cache-dir",
                                   (dir / "cache").string()});
  ASSERT_EQ(o.exitCode, 0) << o.err;
  const double land = b.report["coast"]["land_area_km2"].get<double>();
  const double truth = demLandKm2(orig / "out", 0.5);
  std::printf("land %.2f km², the original DEM's %.2f km²\n", land, truth);
  EXPECT_NEAR(land, truth, 0.03 * truth);
  EXPECT_TRUE(reportOf(dir / "out")["partial"].is_object());
}

// The look at a DEM's values tells its sea convention.
TEST(Init, theLookTellsEachSeaConvention) {
  const int w = 100, h = 100;
  std::vector<float> atZero(w * h), asNodata(w * h), bathy(w * h), inland(w * h);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t i = std::size_t(r) * w + c;
      const float land = float(c - 40) * 5.0f; // the sea west of column 40
      atZero[i] = std::max(0.0f, land);
      asNodata[i] = land > 0 ? land : std::nanf("");
      bathy[i] = land == 0 ? 0.5f : land;
      inland[i] = 200.0f + float(c);
    }
  EXPECT_EQ(lookAtDem(atZero, w).sea, SeaConvention::AtZero);
  const DemLook n = lookAtDem(asNodata, w);
  EXPECT_EQ(n.sea, SeaConvention::AsNodata);
  EXPECT_NEAR(n.nodataShare, 0.41, 1e-9);
  EXPECT_DOUBLE_EQ(n.borderNodata, 1.0);
  EXPECT_EQ(lookAtDem(bathy, w).sea, SeaConvention::TopoBathymetric);
  EXPECT_EQ(lookAtDem(inland, w).sea, SeaConvention::None);
  // Land below sea level beside a sea at 0 (the Jordan valley by the coast) is no sea floor.
  std::vector<float> valley = atZero;
  for (int r = 0; r < 30; ++r)
    for (int c = 70; c < 90; ++c)
      valley[std::size_t(r) * w + c] = -200.0f;
  EXPECT_EQ(lookAtDem(valley, w).sea, SeaConvention::AtZero);
  // Degenerate looks answer, never crash.
  EXPECT_EQ(lookAtDem({}, 0).sea, SeaConvention::None);
  EXPECT_EQ(lookAtDem({1.0f, 2.0f, 3.0f}, 2).sea, SeaConvention::None);
}

TEST(Init, landcoverCodesAreRecognised) {
  std::string why;
  EXPECT_EQ(guessLandcoverCodes({1, 17, 28, 44, 128}, why), "corine-index") << why;
  EXPECT_EQ(guessLandcoverCodes({111, 223, 323, 523}, why), "corine") << why;
  EXPECT_EQ(guessLandcoverCodes({10, 20, 30, 50, 80, 95}, why), "worldcover") << why;
  EXPECT_EQ(guessLandcoverCodes({1.5f, 2}, why), "");
  EXPECT_NE(why.find("non-integer"), std::string::npos);
  EXPECT_EQ(guessLandcoverCodes({7000, 7001}, why), "");
  EXPECT_EQ(guessLandcoverCodes({std::nanf("")}, why), "");
}

// Inputs that do not overlap, a scene already there, a missing DEM: exit 2,
// nothing written.
TEST(Init, badInputsAreRefusedAndWriteNothing) {
  const fs::path dir = test::freshDir("init_bad");
  const fs::path crete = test::sourceDir() / "data_samples/crete_landcover/clc_crete.tif";
  auto r = test::runMacchia(
      {"init", (dir / "a").string(), "--dem", monacoDem().string(), "--landcover", crete.string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  r = test::runMacchia({"init", (dir / "b").string(), "--dem", monacoDem().string(), "--image",
                        (test::sampleDir() / "landsat8_rgb.tif").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("the DEM and the image do not overlap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "b"));
  r = test::runMacchia({"init", (dir / "c").string(), "--dem", (dir / "missing.tif").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("missing.tif"), std::string::npos) << r.err;
  r = test::runMacchia({"init", (dir / "d").string(), "--dem", monacoDem().string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string first = test::readFile(dir / "d/scene.toml");
  r = test::runMacchia(
      {"init", (dir / "d").string(), "--dem", monacoDem().string(), "--name", "x"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(test::readFile(dir / "d/scene.toml"), first);
  r = test::runMacchia({"init", "", "--dem", monacoDem().string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  // A name with quotes and a newline stays one TOML string.
  r = test::runMacchia({"init", (dir / "e").string(), "--dem", monacoDem().string(), "--name",
                        "Cap \"d'Ail\"\n[dem]"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = test::runMacchia({"scene", (dir / "e/scene.toml").string()});
  EXPECT_EQ(r.exitCode, 0) << r.err;
}

// The land-cover map with the DEM: its codes found, its classes the cover.
TEST(Init, aLandcoverMapIsTakenWithItsCodes) {
  const fs::path dir = test::freshDir("init_landcover");
  const fs::path crete = test::sourceDir() / "data_samples/crete_landcover/clc_crete.tif";
  // A DEM of the map's own ground: the map's extent, 1 km cells, heights by column.
  const fs::path dem = dir / "crete_dem.tif";
  {
    GDALAllRegister();
    std::unique_ptr<GDALDataset> m(
        GDALDataset::Open(crete.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    ASSERT_TRUE(m);
    const int w = 264, h = 112;
    std::unique_ptr<GDALDataset> d(GetGDALDriverManager()->GetDriverByName("GTiff")->Create(
        dem.c_str(), w, h, 1, GDT_Float32, nullptr));
    double gt[6];
    m->GetGeoTransform(gt);
    gt[1] *= 10, gt[5] *= 10;
    d->SetGeoTransform(gt);
    d->SetSpatialRef(m->GetSpatialRef());
    std::vector<float> z(std::size_t(w) * h);
    std::vector<float> codes(std::size_t(w) * h);
    ASSERT_EQ(m->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w * 10, h * 10, codes.data(), w, h,
                                            GDT_Float32, 0, 0),
              CE_None);
    for (std::size_t i = 0; i < z.size(); ++i)
      z[i] = codes[i] == 44 || codes[i] == 128 ? 0.0f : 50.0f + float(i % 7) * 20.0f;
    ASSERT_EQ(
        d->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0),
        CE_None);
  }
  const auto r = test::runMacchia(
      {"init", (dir / "scene").string(), "--dem", dem.string(), "--landcover", crete.string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const std::string text = test::readFile(dir / "scene/scene.toml");
  std::printf("%s\n%s", r.out.c_str(), text.c_str());
  EXPECT_NE(text.find("codes = \"corine-index\""), std::string::npos);
  EXPECT_NE(text.find("method = \"landcover\""), std::string::npos);
  const auto b = test::runMacchia({"build", (dir / "scene/scene.toml").string(), "-o",
                                   (dir / "out").string(), "-q", "--until", "coast"});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const auto j = reportOf(dir / "out");
  EXPECT_EQ(j["classify"]["method"], "landcover");
  // Crete's largest covers, as shares of the map's valid pixels (sea
  // included) by its histogram: maquis (243, 322-324) 300,195 of 2,684,729;
  // olive groves (223) 213,784; dry grass (321, 333) 180,449. The map read at
  // 1 km by the most frequent class keeps them to 2 points.
  EXPECT_NEAR(j["classes"]["maquis"].get<double>(), 300195.0 / 2684729.0, 0.02);
  EXPECT_NEAR(j["classes"]["olive_grove"].get<double>(), 213784.0 / 2684729.0, 0.02);
  EXPECT_NEAR(j["classes"]["dry_grass"].get<double>(), 180449.0 / 2684729.0, 0.02);
}

// The sample's other real rasters: the DEM in WGS 84 and in UTM 36N, the
// image as Float32 surface reflectance (its range from its values).
TEST(Init, theSamplesOtherRastersMakeScenesThatBuildTheirLand) {
  const fs::path s = test::sampleDir();
  struct Case {
    const char* name;
    fs::path dem, image;
  };
  for (const Case& c : {Case{"wgs84_rgb", s / "dem_srtm3_wgs84.tif", s / "landsat8_rgb.tif"},
                        Case{"utm_reflectance", s / "dem_srtm3_utm36n_30m.tif",
                             s / "landsat8_sr_reflectance.tif"}}) {
    SCOPED_TRACE(c.name);
    const fs::path dir = test::freshDir(std::string("init_") + c.name);
    const Built b =
        initAndBuild(dir, {"--dem", c.dem.string(), "--image", c.image.string()}, "coast");
    std::printf("%s", b.sceneText.c_str());
    EXPECT_LE(keyLines(b.sceneText), 30);
    if (std::string(c.name) == "utm_reflectance") {
      EXPECT_NE(b.sceneText.find("value_range = [0.0"), std::string::npos);
      EXPECT_NE(b.sceneText.find("Float32: its 0.1 and 99.9 percentiles"), std::string::npos);
    }
    const double land = b.report["coast"]["land_area_km2"].get<double>();
    const double truth = demLandKm2(dir / "out", 0.5);
    std::printf("land %.2f km², the DEM's %.2f km²\n", land, truth);
    EXPECT_NEAR(land, truth, 0.03 * truth);
  }
}
