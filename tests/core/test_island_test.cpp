// The synthetic test island for scale work (issue 18, pipeline/test_island.hpp).
#include "classify/classifier.hpp"
#include "geo/error.hpp"
#include "pipeline/test_island.hpp"
#include "scene/scene.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>

using namespace macchia;
namespace fs = std::filesystem;

TEST(TestIsland, hasTheAskedLandAreaAndBuildsWithTheTemplatesCover) {
  const fs::path dir = test::freshDir("island");
  TestIslandOptions o;
  o.landKm2 = 4.0;
  o.cellM = 40.0;
  o.seed = 7;
  const TestIsland t = makeTestIsland(test::sampleScene(), dir / "a", o);
  EXPECT_NEAR(t.landKm2, 4.0, 0.05);
  EXPECT_NEAR(double(t.width) * t.height * 40 * 40 / 1e6, 8.0, 0.5); // half the grid is sea
  GDALAllRegister();
  for (const char* f : {"dem.tif", "image.tif"}) {
    std::unique_ptr<GDALDataset> ds(
        GDALDataset::Open((dir / "a" / f).c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY));
    ASSERT_TRUE(ds) << f;
    EXPECT_NE(ds->GetSpatialRef(), nullptr) << f;
  }
  // The same options write the same bytes.
  makeTestIsland(test::sampleScene(), dir / "b", o);
  for (const char* f : {"dem.tif", "image.tif", "scene.toml"})
    EXPECT_EQ(test::readFile(dir / "a" / f), test::readFile(dir / "b" / f)) << f;

  const auto r = test::runMacchia({"build", t.scene.string(), "-o", (dir / "out").string(), "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out" / "report.json"));
  EXPECT_NEAR(j["coast"]["land_area_km2"].get<double>(), 4.0, 0.4);
  // The template's rules read the painted colours back: several covers, not one.
  int classesUsed = 0;
  for (auto& [name, share] : j["classes"].items())
    classesUsed += share.get<double>() > 0.005;
  EXPECT_GE(classesUsed, 5) << j["classes"];
  EXPECT_GT(j["plants"].size(), 5u);
}

TEST(TestIsland, refusesATrainedTemplateAndSizesOutOfRange) {
  const fs::path dir = test::freshDir("island_bad");
  TestIslandOptions o;
  o.landKm2 = 1.0;
  EXPECT_THROW(makeTestIsland(test::sampleDir() / "scene_trained.toml", dir, o), InputError);
  o.landKm2 = -1;
  EXPECT_THROW(makeTestIsland(test::sampleScene(), dir, o), InputError);
  o.landKm2 = 1.0;
  o.cellM = 0.0;
  EXPECT_THROW(makeTestIsland(test::sampleScene(), dir, o), InputError);
}

// --share (issue 38's benchmark island): a real island's land-cover shares, e.g.
// the sample's 21 % maquis, read back by the template's own rules; a share the
// land cannot hold, an unknown class or a bad number is a clear error.
TEST(TestIsland, aShareGivesItsClassThatShareOfTheLand) {
  const fs::path dir = test::freshDir("island_shares");
  TestIslandOptions o;
  o.landKm2 = 4.0;
  o.shares = {{"maquis", 0.21}, {"pine_oak_woodland", 0.08}};
  const TestIsland t = makeTestIsland(test::sampleScene(), dir / "a", o);
  // The painted image read with the template's HSV rules, pixel by pixel, over land.
  const Scene like = loadScene(test::sampleScene());
  const classify::Classifier rules(like.classify.classes);
  GDALAllRegister();
  std::unique_ptr<GDALDataset> img(
      GDALDataset::Open((dir / "a/image.tif").c_str(), GDAL_OF_RASTER));
  std::unique_ptr<GDALDataset> dem(GDALDataset::Open((dir / "a/dem.tif").c_str(), GDAL_OF_RASTER));
  ASSERT_TRUE(img && dem);
  const int n = t.width * t.height;
  std::vector<std::uint8_t> rgb(std::size_t(n) * 3);
  std::vector<float> z(static_cast<std::size_t>(n));
  ASSERT_EQ(img->RasterIO(GF_Read, 0, 0, t.width, t.height, rgb.data(), t.width, t.height, GDT_Byte,
                          3, nullptr, 3, 3 * t.width, 1, nullptr),
            CE_None);
  ASSERT_EQ(dem->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, t.width, t.height, z.data(), t.width,
                                            t.height, GDT_Float32, 0, 0, nullptr),
            CE_None);
  std::map<std::string, double> share;
  double land = 0;
  for (int i = 0; i < n; ++i) {
    if (!(z[std::size_t(i)] > 0.5f)) continue;
    ++land;
    const int k = rules.classOf(
        {rgb[3 * std::size_t(i)], rgb[3 * std::size_t(i) + 1], rgb[3 * std::size_t(i) + 2]});
    share[like.classify.classes.classes[std::size_t(k)].name] += 1;
  }
  const double maquis = share["maquis"] / land, woods = share["pine_oak_woodland"] / land;
  std::printf("land shares: maquis %.4f, woodland %.4f\n", maquis, woods);
  EXPECT_NEAR(maquis, 0.21, 0.005);
  EXPECT_NEAR(woods, 0.08, 0.005);
  o.shares = {{"maquis", 0.95}};
  EXPECT_THROW(makeTestIsland(test::sampleScene(), dir / "b", o), InputError);
  o.shares = {{"cactus", 0.1}};
  EXPECT_THROW(makeTestIsland(test::sampleScene(), dir / "b", o), InputError);
  const auto bad = test::runMacchia({"test-island", "-o", (dir / "c").string(), "--like",
                                     test::sampleScene().string(), "--share", "maquis=lots"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("--share maquis=lots: expected CLASS=F"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "c" / "scene.toml"));
}
