// The synthetic test island for scale work (issue 18, pipeline/test_island.hpp).
#include "geo/error.hpp"
#include "pipeline/test_island.hpp"
#include "scene/scene.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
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
