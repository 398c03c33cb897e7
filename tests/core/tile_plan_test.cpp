// The tile grid of a tiled build and `macchia plan` (issue 38, docs/tiling.md).
#include "geo/error.hpp"
#include "pipeline/tile_plan.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <set>

using namespace macchia;
namespace fs = std::filesystem;

// The cores partition the island's regions; each is whole mesh tiles; its halo
// is the core and 6 regions east and west, 3 north and south, clipped.
TEST(TilePlan, coresPartitionTheRegionsAndHalosAddTheScattersReach) {
  const geo::GridSpec island{263, 246, -3945.0, 3690.4, 30.0};
  for (const double km : {0.5, 3.0, 5.0, 100.0}) {
    const TileGrid g = planTileGrid(island, 128.0, 1024.0, km);
    EXPECT_EQ(g.islandCols, 62);
    EXPECT_EQ(g.islandRows, 58);
    EXPECT_EQ(g.tileRegions % 8, 0) << km; // whole 1,024 m mesh tiles
    EXPECT_NEAR(g.tileRegions * 128.0, std::max(1024.0, km * 1000), 512.0) << km;
    std::vector<int> owner(std::size_t(g.islandCols * g.islandRows), 0);
    std::set<std::string> ids;
    for (const PlannedTile& t : g.tiles) {
      ids.insert(t.id);
      for (int r = t.core.row0; r < t.core.row0 + t.core.rows; ++r)
        for (int c = t.core.col0; c < t.core.col0 + t.core.cols; ++c)
          ++owner[std::size_t(r * g.islandCols + c)];
      EXPECT_EQ(t.halo.col0, std::max(0, t.core.col0 - 6)) << t.id;
      EXPECT_EQ(t.halo.row0, std::max(0, t.core.row0 - 3)) << t.id;
      EXPECT_EQ(t.halo.col0 + t.halo.cols, std::min(62, t.core.col0 + t.core.cols + 6)) << t.id;
      EXPECT_EQ(t.halo.row0 + t.halo.rows, std::min(58, t.core.row0 + t.core.rows + 3)) << t.id;
    }
    EXPECT_EQ(ids.size(), g.tiles.size());
    EXPECT_EQ(std::count(owner.begin(), owner.end(), 1), std::ptrdiff_t(owner.size())) << km;
    EXPECT_EQ(int(g.tiles.size()), g.cols * g.rows);
  }
  for (const double bad : {0.0, 0.4, -3.0, 1e9, std::nan("")})
    EXPECT_THROW(planTileGrid(island, 128.0, 1024.0, bad), InputError) << bad;
}

// `macchia plan` on the light sample: the global pass once, the tiles' cores
// hold its land exactly once, their estimates add up to the island's, and the
// same plan comes out byte for byte.
TEST(TilePlan, planWritesTheGlobalPassAndATileGridThatHoldsTheIsland) {
  const fs::path dir = test::freshDir("tile_plan");
  const fs::path scene = test::writeSampleScene(dir, true);
  const fs::path job = dir / "job";
  const auto r = test::runMacchia({"plan", scene.string(), "-o", job.string(), "--tile-km", "1"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("planned"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::readFile(job / "plan.json"));
  EXPECT_EQ(j["format"], "macchia-plan");
  ASSERT_GE(j["tiles"].size(), 4u);
  const auto report = nlohmann::json::parse(test::readFile(job / "global" / "report.json"));
  EXPECT_TRUE(report.contains("partial")); // the stages to the coast, once
  double land = 0;
  std::size_t plants = 0;
  for (const auto& t : j["tiles"]) {
    land += t["core_land_km2"].get<double>();
    plants += t["estimate"]["high_cover_plants"].get<std::size_t>();
    EXPECT_GT(t["estimate"]["memory_mb"].get<double>(), 0) << t["id"];
  }
  EXPECT_NEAR(land, j["island"]["land_km2"].get<double>(), 0.01);
  EXPECT_NEAR(land, report["coast"]["land_area_km2"].get<double>(),
              0.01 * report["coast"]["land_area_km2"].get<double>());
  // The tasks together do the island's work and the halos' on top, no less.
  const auto island = j["island"]["estimate"]["high_cover_plants"].get<std::size_t>();
  EXPECT_GE(double(plants), 0.99 * double(island));
  EXPECT_GT(j["island"]["tasks_over_island"]["dem_cells"].get<double>(), 1.0);
  GDALAllRegister();
  for (const char* f : {"sea_mask.tif", "classes.tif", "shore_distance.tif", "dem_local.tif"}) {
    std::unique_ptr<GDALDataset> ds(
        GDALDataset::Open((job / "global" / f).c_str(), GDAL_OF_RASTER));
    ASSERT_TRUE(ds) << f;
    EXPECT_NE(ds->GetSpatialRef(), nullptr) << f;
  }
  const std::string first = test::readFile(job / "plan.json");
  const auto again =
      test::runMacchia({"plan", scene.string(), "-o", job.string(), "--tile-km", "1", "-q"});
  ASSERT_EQ(again.exitCode, 0) << again.err;
  EXPECT_EQ(test::readFile(job / "plan.json"), first);

  // Bad input: exit 2, naming the flag, nothing written.
  for (const char* km : {"0", "-1", "nan", "1e6"}) {
    const fs::path other = dir / ("bad_" + std::string(km));
    const auto bad =
        test::runMacchia({"plan", scene.string(), "-o", other.string(), "--tile-km", km});
    EXPECT_EQ(bad.exitCode, 2) << km;
    EXPECT_NE(bad.err.find("--tile-km"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(other / "plan.json")) << km;
  }
  test::writeFile(dir / "notajob" / "x.txt", "mine");
  const auto taken = test::runMacchia({"plan", scene.string(), "-o", (dir / "notajob").string()});
  EXPECT_EQ(taken.exitCode, 2);
  EXPECT_NE(taken.err.find("neither empty nor a plan"), std::string::npos) << taken.err;
  EXPECT_EQ(test::readFile(dir / "notajob" / "x.txt"), "mine");
  test::writeFile(dir / "notours" / "plan.json", "{\"format\": \"someone else's\"}");
  const auto other = test::runMacchia({"plan", scene.string(), "-o", (dir / "notours").string()});
  EXPECT_EQ(other.exitCode, 2);
  EXPECT_FALSE(fs::exists(dir / "notours" / "global"));
}
