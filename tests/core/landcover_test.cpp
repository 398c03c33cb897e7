// Land cover from a land-cover map (issue 36): the real CORINE raster of
// Crete read and mapped to covers, and on the sample a coarse map made from
// its own class map: method "landcover" and training_from "landcover".
#include "classify/landcover.hpp"
#include "scene/scene.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

fs::path creteMap() {
  return test::sourceDir() / "data_samples/crete_landcover/clc_crete.tif";
}

// Reads band 1 of a raster whole.
geo::Grid<float> readWhole(const fs::path& file) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(file.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!ds) throw std::runtime_error("cannot open " + file.string());
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  geo::Grid<float> g(geo::GridSpec{w, h, 0.0, double(h), 1.0});
  if (ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, g.values().data(), w, h, GDT_Float32, 0,
                                     0) != CE_None)
    throw std::runtime_error("cannot read " + file.string());
  return g;
}

} // namespace

// Every pixel value of PROVENANCE.md's exact histogram, and each to the cover
// that docs/scene.md's table gives its CORINE class.
TEST(Landcover, theCreteCorineRasterHasItsHistogramAndMapsToCovers) {
  const geo::Grid<float> codes = readWhole(creteMap());
  EXPECT_EQ(codes.width(), 2647);
  EXPECT_EQ(codes.height(), 1126);
  std::map<int, std::int64_t> hist;
  for (float v : codes.values())
    ++hist[int(v)];
  const std::map<int, std::int64_t> expected = {
      {1, 910},     {2, 10232},    {3, 1939},    {4, 655},   {5, 204},     {6, 1323},
      {7, 584},     {8, 87},       {9, 341},     {11, 2112}, {12, 3227},   {13, 5613},
      {15, 18029},  {16, 5003},    {17, 213784}, {18, 5947}, {20, 44412},  {21, 65950},
      {22, 123},    {23, 7096},    {24, 21883},  {25, 1012}, {26, 146264}, {27, 1295},
      {28, 201107}, {29, 31843},   {30, 437},    {31, 6427}, {32, 34185},  {33, 412},
      {41, 675},    {44, 1851618}, {128, 295793}};
  EXPECT_EQ(hist, expected);

  // The scene's reading of codes = "corine-index" with the preset's classes.
  const fs::path dir = test::freshDir("landcover_crete");
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n[landcover]\npath = \"" + creteMap().string() +
                                      "\"\ncodes = \"corine-index\"\n");
  const Scene scene = loadScene(dir / "s.toml");
  ASSERT_TRUE(scene.classify.landcover);
  EXPECT_EQ(scene.classify.method, ClassifyMethod::Landcover);
  const auto& classes = scene.classify.classes.classes;
  const geo::Grid<std::uint8_t> map =
      classify::landcoverClassMap(codes, scene.classify.landcover->classOf);
  std::map<classify::Cover, std::int64_t> cover;
  std::int64_t none = 0;
  for (std::size_t i = 0; i < map.values().size(); ++i) {
    const std::uint8_t k = map.values()[i];
    if (k == classify::kNoClass)
      ++none;
    else
      ++cover[classes[k].cover];
  }
  // 128 (outside) is no data; 44 (523, sea and ocean) and 41 (512) are water.
  EXPECT_EQ(none, 295793);
  EXPECT_EQ(cover[classify::Cover::Water], 1851618 + 675);
  // Maquis: 243, 322, 323 (sclerophyllous vegetation), 324.
  EXPECT_EQ(cover[classify::Cover::Shrub], 65950 + 1295 + 201107 + 31843);
  // Forest: 244, 311, 312, 313.
  EXPECT_EQ(cover[classify::Cover::Trees], 123 + 7096 + 21883 + 1012);
  // Grass: sport grounds (142), pastures (231), natural grassland (321), sparse vegetation (333).
  EXPECT_EQ(cover[classify::Cover::Grass], 2112 + 5947 + 146264 + 34185);
  // Crops: arable (211, 212), vineyards (221), orchards (222), olive groves (223), mixed (242).
  EXPECT_EQ(cover[classify::Cover::Crops], 3227 + 5613 + 18029 + 5003 + 213784 + 44412);
  EXPECT_EQ(cover[classify::Cover::Built], 910 + 10232 + 1939 + 655 + 204 + 1323 + 341);
  EXPECT_EQ(cover[classify::Cover::Sand], 437);
  EXPECT_EQ(cover[classify::Cover::Bare], 584 + 87 + 412 + 6427);
  std::printf("Crete: %zu codes mapped; olive groves -> %s, 323 -> %s\n",
              scene.classify.landcover->classOf.size(),
              classes[map.values()[std::size_t(
                          std::find(codes.values().begin(), codes.values().end(), 17.0f) -
                          codes.values().begin())]]
                  .name.c_str(),
              classes[map.values()[std::size_t(
                          std::find(codes.values().begin(), codes.values().end(), 28.0f) -
                          codes.values().begin())]]
                  .name.c_str());
}

namespace {

// A coarse CORINE map of the sample's ground: its own class map (the sample
// bundle's classes.tif) as three-digit codes, to 100 m in EPSG:3035 by the
// most frequent class, as the EEA's map is.
fs::path coarseSampleMap(const fs::path& dir) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> src(GDALDataset::Open((test::sampleBundle() / "classes.tif").c_str(),
                                                     GDAL_OF_RASTER | GDAL_OF_READONLY));
  if (!src) throw std::runtime_error("no classes.tif in the sample bundle");
  const int w = src->GetRasterXSize(), h = src->GetRasterYSize();
  std::vector<std::uint8_t> cls(std::size_t(w) * h);
  if (src->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, cls.data(), w, h, GDT_Byte, 0, 0) !=
      CE_None)
    throw std::runtime_error("cannot read classes.tif");
  // The preset's classes, in its order, as CORINE codes.
  const std::int16_t code[] = {523, 512, 523, 312, 323, 231, 331, 112, 321, 332};
  std::vector<std::int16_t> codes(cls.size(), 0);
  for (std::size_t i = 0; i < cls.size(); ++i)
    codes[i] = cls[i] < 10 ? code[cls[i]] : 0;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  std::unique_ptr<GDALDataset> m(mem->Create("", w, h, 1, GDT_Int16, nullptr));
  double gt[6];
  src->GetGeoTransform(gt);
  m->SetGeoTransform(gt);
  m->SetSpatialRef(src->GetSpatialRef());
  m->GetRasterBand(1)->SetNoDataValue(0);
  EXPECT_EQ(
      m->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, w, h, codes.data(), w, h, GDT_Int16, 0, 0),
      CE_None);
  const char* argv[] = {"-r",     "mode",      "-tr", "100",   "100",
                        "-t_srs", "EPSG:3035", "-of", "GTiff", nullptr};
  GDALWarpAppOptions* o = GDALWarpAppOptionsNew(const_cast<char**>(argv), nullptr);
  const fs::path out = dir / "clc_sample_100m.tif";
  GDALDatasetH in = GDALDataset::ToHandle(m.get());
  int bad = 0;
  // The local frame's projection has no inside for the whole of the world:
  // GDAL's probing of its edges reports that, harmlessly.
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDatasetH res = GDALWarp(out.c_str(), nullptr, 1, &in, o, &bad);
  CPLPopErrorHandler();
  GDALWarpAppOptionsFree(o);
  if (!res || bad) throw std::runtime_error("gdalwarp of the coarse map failed");
  GDALClose(res);
  return out;
}

std::string sampleInputs() {
  const fs::path s = test::sampleDir();
  return "[dem]\npaths = [\"" + (s / "srtm3_tiles/N32E034.hgt").string() + "\", \"" +
         (s / "srtm3_tiles/N32E035.hgt").string() + "\"]\n";
}

} // namespace

// A DEM and a land-cover map alone: the map's classes drive the cover, in
// the shares the map has (the sea aside, which the DEM decides).
TEST(Landcover, methodLandcoverTakesTheMapAsTheClassMap) {
  const fs::path dir = test::freshDir("landcover_method");
  const fs::path map = coarseSampleMap(dir);
  test::writeFile(dir / "s.toml", "[scene]\nseed = 5\n" + sampleInputs() +
                                      "[landcover]\npath = \"" + map.string() +
                                      "\"\n[frame]\ncell_m = 30\n");
  const auto r = test::runMacchia(
      {"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "--until", "texture"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  EXPECT_EQ(j["classify"]["method"], "landcover");
  EXPECT_EQ(j["classify"]["landcover"]["codes"], "corine");
  EXPECT_FALSE(j.contains("haze")); // no image
  // The map's class shares (the sample's HSV classes, resampled twice) hold.
  const auto sample = nlohmann::json::parse(test::readFile(test::sampleBundle() / "report.json"));
  for (const char* name : {"pine_oak_woodland", "built_up", "dry_grass"}) {
    const double here = j["classes"][name].get<double>();
    const double there = sample["classes"][name].get<double>();
    std::printf("%-18s map %.3f, sample %.3f\n", name, here, there);
    EXPECT_NEAR(here, there, 0.25 * there) << name;
  }
  EXPECT_TRUE(fs::exists(dir / "out/classes.tif"));
  EXPECT_TRUE(fs::exists(dir / "out/splat_0.png") || fs::exists(dir / "out/colormap.tif"));
}

// With the image: the forest trained on the map's interior pixels, its
// agreement with the map under spatial folds in the report.
TEST(Landcover, trainingFromLandcoverTrainsTheForestOnTheMapsInterior) {
  const fs::path dir = test::freshDir("landcover_training");
  const fs::path map = coarseSampleMap(dir);
  test::writeFile(dir / "s.toml", "[scene]\nseed = 5\n" + sampleInputs() + "[image]\npath = \"" +
                                      (test::sampleDir() / "landsat8_rgb.tif").string() +
                                      "\"\n[landcover]\npath = \"" + map.string() +
                                      "\"\n[classify]\nmethod = \"trained\"\ntraining_from = "
                                      "\"landcover\"\n[frame]\ncell_m = 30\n");
  const auto r = test::runMacchia(
      {"build", (dir / "s.toml").string(), "-o", (dir / "out").string(), "--until", "coast"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out/report.json"));
  const auto& c = j["classify"];
  EXPECT_EQ(c["method"], "trained");
  EXPECT_EQ(c["training_from"], "landcover");
  std::int64_t total = 0;
  for (const auto& [name, n] : c["training_pixels"].items())
    total += n.get<std::int64_t>();
  EXPECT_GT(total, 1000);
  EXPECT_LE(total, c["landcover_interior_pixels"].get<std::int64_t>());
  EXPECT_EQ(c["accuracy"]["method"], "spatial_cv");
  const double overall = c["accuracy"]["overall"].get<double>();
  std::printf("trained on %lld map pixels: spatial CV agreement %.3f\n", (long long)total, overall);
  EXPECT_GT(overall, 0.7);
  EXPECT_LE(overall, 1.0);
}

// Bad [landcover] input: named by key.
TEST(Landcover, badLandcoverInputIsNamed) {
  const std::string map = creteMap().string();
  EXPECT_NE(test::sceneErrorOnSampleDem("[landcover]\npath = \"" + map + "\"\ncodes = \"clc\"\n",
                                        "lc_bad_codes")
                .find("landcover.codes"),
            std::string::npos);
  EXPECT_NE(test::sceneErrorOnSampleDem("[landcover]\npath = \"" + map +
                                            "\"\n[landcover.codes]\n323 = \"no_such_class\"\n",
                                        "lc_bad_class")
                .find("no class is named \"no_such_class\""),
            std::string::npos);
  EXPECT_NE(test::sceneErrorOnSampleDem("[landcover]\npath = \"" + map +
                                            "\"\n[landcover.codes]\nmaquis = \"maquis\"\n",
                                        "lc_bad_key")
                .find("expected a numeric code"),
            std::string::npos);
  EXPECT_NE(test::sceneErrorOnSampleDem("[classify]\ntraining_from = \"landcover\"\n", "lc_none")
                .find("needs a [landcover] map"),
            std::string::npos);
  // Crete does not overlap Haifa.
  const fs::path dir = test::freshDir("landcover_apart");
  test::writeFile(dir / "s.toml", sampleInputs() + "[landcover]\npath = \"" + map +
                                      "\"\ncodes = \"corine-index\"\n");
  const auto r =
      test::runMacchia({"build", (dir / "s.toml").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("does not overlap"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}
