// Inland water at its own level (issue 35): the Sea of Galilee in the
// sample's SRTM tiles, basins below sea level, and flat land that must stay land.
#include "pipeline/test_island.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "stages/scattering.hpp"
#include "stages/town.hpp"
#include "support/dem_edit.hpp"
#include "support/test_support.hpp"

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <ogrsf_frmts.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

struct Built {
  Georeferenced geo;
  classify::Coast coast;
};

Built build(const fs::path& scene) {
  const Scene s = loadScene(scene);
  Built b;
  b.geo = Georeferencer(s.georeference).run();
  const auto classes = classifyImage(s.classify, b.geo);
  resolveDem(s.dem, b.geo, classes);
  b.coast = reconstructCoastline(s.sea, b.geo, classes);
  return b;
}

fs::path demScene(const fs::path& dir, const std::string& demKeys, const std::string& extra = "") {
  fs::create_directories(dir);
  test::writeFile(dir / "scene.toml",
                  "[scene]\npreset = \"none\"\n[dem]\n" + demKeys + "\n" + extra + "\n[mesh]\n");
  return dir / "scene.toml";
}

std::string tiles() {
  const fs::path t = test::sampleDir() / "srtm3_tiles";
  return "paths = [\"" + (t / "N32E034.hgt").string() + "\", \"" + (t / "N32E035.hgt").string() +
         "\"]";
}

// Lake cells of a build inside DEM pixels [c0, c0+n) x [r0, r0+n) of `d`, and all cells there.
std::pair<std::size_t, std::size_t> lakeCellsIn(const Built& b, const test::EditableDem& d, int c0,
                                                int r0, int n) {
  const auto& z = b.geo.elevationM;
  std::size_t in = 0, lake = 0;
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const geo::LonLat ll = b.geo.frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const double pc = (ll.lon - d.gt[0]) / d.gt[1], pr = (ll.lat - d.gt[3]) / d.gt[5];
      if (pc >= c0 && pc < c0 + n && pr >= r0 && pr < r0 + n)
        ++in, lake += !b.coast.lakeIds.empty() && b.coast.lakeIds(c, r) != 0;
    }
  return {lake, in};
}

// The sample's SRTM with a square of n pixels at (c0, r0) set by `height(c, r)`.
fs::path edited(const fs::path& dir, const std::string& name, int c0, int r0, int n,
                const std::function<float(int, int)>& height) {
  test::EditableDem d = test::readDem(test::sampleDir() / "dem_srtm3_wgs84.tif");
  for (int r = r0; r < r0 + n; ++r)
    for (int c = c0; c < c0 + n; ++c)
      d.at(c, r) = height(c, r);
  return test::writeDem(d, dir / (name + ".tif"));
}

} // namespace

// SRTM writes the Sea of Galilee as one flat level, -216 m over ~23,000 of its
// pixels: one lake at that level, not land and not the sea, in the DEM-only
// build of the two tiles (as bench/dem_only_build builds them, at 90 m here).
TEST(Lakes, theSeaOfGalileeIsOneLakeAtItsOwnLevel) {
  const fs::path dir = test::freshDir("lakes_galilee");
  const fs::path scene = demScene(dir, tiles(), "[frame]\ncell_m = 90\n");
  const auto r =
      test::runMacchia({"build", scene.string(), "-o", (dir / "out").string(), "--no-cache", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(test::readFile(dir / "out" / "report.json"));
  const auto& lakes = j["water"]["lakes"];
  ASSERT_EQ(lakes["count"], 1) << lakes;
  const auto& g = lakes["items"][0];
  EXPECT_NEAR(g["level_m"].get<double>(), -216.0, 1.0);
  EXPECT_NEAR(g["area_km2"].get<double>(), 166.0, 0.1 * 166.0); // the lake's real area
  EXPECT_NEAR(g["lat"].get<double>(), 32.82, 0.05);
  EXPECT_NEAR(g["lon"].get<double>(), 35.59, 0.05);
  EXPECT_EQ(g["source"], "dem");
  // The water layers: water_mask.tif numbers it (1 sea, 2 the first lake), and
  // coast.geojson holds its polygon at its level; neither is sea.
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open((dir / "out" / "water_mask.tif").c_str(),
                                                    GDAL_OF_RASTER | GDAL_OF_READONLY));
  ASSERT_TRUE(ds);
  ASSERT_NE(ds->GetSpatialRef(), nullptr);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::vector<std::uint16_t> water(std::size_t(w) * h);
  ASSERT_EQ(
      ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, water.data(), w, h, GDT_UInt16, 0, 0),
      CE_None);
  std::size_t lakeCells = 0;
  for (auto v : water)
    lakeCells += v == 2;
  EXPECT_EQ(double(lakeCells), g["cells"].get<double>());
  std::unique_ptr<GDALDataset> coast(GDALDataset::Open((dir / "out" / "coast.geojson").c_str(),
                                                       GDAL_OF_VECTOR | GDAL_OF_READONLY));
  ASSERT_TRUE(coast);
  int lakePolygons = 0;
  for (auto& f : *coast->GetLayer(0))
    if (std::string(f->GetFieldAsString("kind")) == "water") {
      ++lakePolygons;
      EXPECT_STREQ(f->GetFieldAsString("water"), "lake");
      EXPECT_NEAR(f->GetFieldAsDouble("level_m"), -216.0, 1.0);
    }
  EXPECT_EQ(lakePolygons, 1);
}

// Flat land stays land: the sample's coastal plain (SRTM's integer metres make
// flat plateaus there), a quarry floor levelled to within SRTM's noise, and a
// terrace cut level into a slope, each larger than water.lake_min_area_m2.
TEST(Lakes, flatLandIsNoLakeTheCoastalPlainAQuarryFloorATerrace) {
  const fs::path dir = test::freshDir("lakes_flat_land");
  const fs::path srtm = test::sampleDir() / "dem_srtm3_wgs84.tif";
  EXPECT_TRUE(
      build(demScene(dir / "plain", "path = \"" + srtm.string() + "\"")).geo.lakes.lakes.empty());
  EXPECT_TRUE(build(test::writeSampleScene(dir / "sample", false)).geo.lakes.lakes.empty());

  // A quarry 16 x 16 pixels (~1.6 km²) sunk 25 m into the Carmel, its floor
  // level but for SRTM's metre noise.
  test::EditableDem d = test::readDem(srtm);
  const int qc = 100, qr = 110, n = 16;
  ASSERT_GT(d.at(qc, qr), 50.0f);
  float floorM = 1e9f;
  for (int r = qr; r < qr + n; ++r)
    for (int c = qc; c < qc + n; ++c)
      floorM = std::min(floorM, d.at(c, r) - 25.0f);
  std::uint32_t s = 12345;
  const fs::path quarry = edited(dir, "quarry", qc, qr, n, [&](int, int) {
    s = s * 1664525u + 1013904223u;
    return std::round(floorM + float(s >> 8) / float(1 << 24) * 4.0f - 2.0f);
  });
  const Built q = build(demScene(dir / "quarry", "path = \"" + quarry.string() + "\""));
  EXPECT_TRUE(q.geo.lakes.lakes.empty()) << q.geo.lakes.lakes.front().levelM;
  // The quarry is a pit (its rim higher all round), so only its noise tells it from a lake.
  EXPECT_GT(d.at(qc - 1, qr - 1), floorM + 10.0f);

  // A terrace: the same square levelled at its mean height, the slope running on below it.
  double mean = 0;
  for (int r = qr; r < qr + n; ++r)
    for (int c = qc; c < qc + n; ++c)
      mean += d.at(c, r);
  mean /= n * n;
  const fs::path terrace =
      edited(dir, "terrace", qc, qr, n, [&](int, int) { return float(std::round(mean)); });
  const Built t = build(demScene(dir / "terrace", "path = \"" + terrace.string() + "\""));
  EXPECT_TRUE(t.geo.lakes.lakes.empty()) << t.geo.lakes.lakes.front().levelM;
}

// A closed basin written flat below sea level (the Dead Sea's kind) is a lake
// at its level, not the sea; a lagoon at the sea's level open to the sea is sea.
TEST(Lakes, aFlatBasinBelowSeaLevelIsALakeButALagoonOpenToTheSeaIsSea) {
  const fs::path dir = test::freshDir("lakes_basin");
  test::EditableDem d = test::readDem(test::sampleDir() / "dem_srtm3_wgs84.tif");
  const int bc = 100, br = 110, n = 16;
  const fs::path basin = edited(dir, "basin", bc, br, n, [](int, int) { return -30.0f; });
  const Built b = build(demScene(dir / "basin", "path = \"" + basin.string() + "\""));
  ASSERT_EQ(b.geo.lakes.lakes.size(), 1u);
  EXPECT_NEAR(b.geo.lakes.lakes[0].levelM, -30.0, 1e-3);
  const auto [lake, in] = lakeCellsIn(b, d, bc + 1, br + 1, n - 2);
  EXPECT_EQ(lake, in);
  for (std::size_t i = 0; i < b.coast.sea.values().size(); ++i)
    if (b.coast.lakeIds.values()[i]) ASSERT_EQ(b.coast.sea.values()[i], 0) << "a lake cell is sea";
  // Its bed lies under its surface (1 m), as nodata sea lies under the sea's.
  for (std::size_t i = 0; i < b.geo.elevationM.values().size(); ++i)
    if (b.coast.lakeIds.values()[i]) ASSERT_LE(b.geo.elevationM.values()[i], -30.0f - 0.99f);

  // The same square at 0 m joined to the sea by a channel: part of the sea.
  test::EditableDem l = d;
  int seaC = -1; // the open sea's last pixel on the row, running from the west edge
  while (seaC + 1 < bc && l.at(seaC + 1, br + n / 2) <= 0.0f)
    ++seaC;
  ASSERT_GE(seaC, 0);
  for (int r = br; r < br + n; ++r)
    for (int c = bc; c < bc + n; ++c)
      l.at(c, r) = 0.0f;
  for (int c = seaC; c < bc; ++c)
    for (int r = br + n / 2 - 1; r <= br + n / 2 + 1; ++r)
      l.at(c, r) = 0.0f;
  const Built lagoon = build(demScene(
      dir / "lagoon", "path = \"" + test::writeDem(l, dir / "lagoon.tif").string() + "\""));
  EXPECT_TRUE(lagoon.geo.lakes.lakes.empty());
  const auto& z = lagoon.geo.elevationM;
  std::size_t seaIn = 0, cells = 0;
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const geo::LonLat ll = lagoon.geo.frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const double pc = (ll.lon - d.gt[0]) / d.gt[1], pr = (ll.lat - d.gt[3]) / d.gt[5];
      if (pc >= bc + 1 && pc < bc + n - 1 && pr >= br + 1 && pr < br + n - 1)
        ++cells, seaIn += lagoon.coast.sea(c, r);
    }
  ASSERT_GT(cells, 50u);
  EXPECT_EQ(seaIn, cells);
}

// Where the image calls flat ground water over a large area and the DEM did
// not flatten it (a LiDAR or photogrammetric DTM keeps the water's noise), the
// lake is the image's, at the DEM's level there. Nothing grows or is built in
// a lake.
TEST(Lakes, theImagesWaterOnFlatGroundIsALakeWhereNothingGrowsOrIsBuilt) {
  const fs::path dir = test::freshDir("lakes_image");
  TestIslandOptions o;
  o.landKm2 = 4.0;
  o.cellM = 40.0;
  o.seed = 7;
  const TestIsland island = makeTestIsland(test::sampleScene(), dir / "island", o);
  test::EditableDem d = test::readDem(dir / "island" / "dem.tif");
  // The land cell farthest from the sea, lowered to a reservoir at 60 m
  // (within 40 cm: the DTM's noise) in a bowl that rises round it.
  int lc = 0, lr = 0;
  double best = -1;
  for (int r = 12; r < d.h - 12; ++r)
    for (int c = 12; c < d.w - 12; ++c) {
      double nearest = 1e9;
      for (int rr = r - 12; rr <= r + 12; ++rr)
        for (int cc = c - 12; cc <= c + 12; ++cc)
          if (d.at(cc, rr) <= 0.5f) nearest = std::min(nearest, std::hypot(cc - c, rr - r));
      if (nearest > best) best = nearest, lc = c, lr = r;
    }
  ASSERT_GE(best, 12.0);
  const double levelM = 60.0, radius = 7.0;
  std::uint32_t s = 99;
  for (int r = lr - 12; r <= lr + 12; ++r)
    for (int c = lc - 12; c <= lc + 12; ++c) {
      const double dist = std::hypot(c - lc, r - lr);
      s = s * 1664525u + 1013904223u;
      if (dist < radius)
        d.at(c, r) = float(levelM + (double(s >> 8) / double(1 << 24) - 0.5) * 0.8);
      else
        d.at(c, r) = std::max(d.at(c, r), float(levelM + 3.0 + 4.0 * (dist - radius)));
    }
  test::writeDem(d, dir / "island" / "dem.tif");
  {
    // The image: the reservoir in the sea's own colour.
    GDALAllRegister();
    std::unique_ptr<GDALDataset> img(
        GDALDataset::Open((dir / "island" / "image.tif").c_str(), GDAL_OF_RASTER | GDAL_OF_UPDATE));
    ASSERT_TRUE(img);
    std::uint8_t sea[3];
    for (int b = 0; b < 3; ++b)
      ASSERT_EQ(
          img->GetRasterBand(b + 1)->RasterIO(GF_Read, 0, 0, 1, 1, &sea[b], 1, 1, GDT_Byte, 0, 0),
          CE_None);
    for (int r = lr - 12; r <= lr + 12; ++r)
      for (int c = lc - 12; c <= lc + 12; ++c)
        if (std::hypot(c - lc, r - lr) < radius)
          for (int b = 0; b < 3; ++b)
            ASSERT_EQ(img->GetRasterBand(b + 1)->RasterIO(GF_Write, c, r, 1, 1, &sea[b], 1, 1,
                                                          GDT_Byte, 0, 0),
                      CE_None);
  }
  const Scene scene = loadScene(island.scene);
  Georeferenced geo = Georeferencer(scene.georeference).run();
  const auto classes = classifyImage(scene.classify, geo);
  resolveDem(scene.dem, geo, classes);
  ASSERT_EQ(geo.lakes.lakes.size(), 1u);
  const Lake& lake = geo.lakes.lakes[0];
  EXPECT_EQ(lake.source, "image");
  EXPECT_NEAR(lake.levelM, levelM, 0.5);
  EXPECT_NEAR(lake.areaKm2, M_PI * radius * radius * 40 * 40 / 1e6, 0.3 * lake.areaKm2);
  const auto coast = reconstructCoastline(scene.sea, geo, classes);
  auto inLake = [&](double x, double y) {
    const auto& sp = coast.lakeIds.spec();
    const int c = int(std::floor(sp.colOf(x) + 0.5)), r = int(std::floor(sp.rowOf(y) + 0.5));
    return c >= 0 && r >= 0 && c < sp.width && r < sp.height && coast.lakeIds(c, r) != 0;
  };
  const auto sc = scatterCover(scene.scatter, geo, classes, coast);
  ASSERT_TRUE(sc);
  ASSERT_GT(sc->plants.size(), 100u);
  for (const auto& p : sc->plants)
    ASSERT_FALSE(inLake(p.x, p.y)) << p.x << " " << p.y;
  std::size_t grass = 0;
  for (int r = 0; r < sc->grass.regions.count(); ++r)
    for (const auto& g : sc->grass.perRegion[std::size_t(r)]) {
      const auto p = sc->grass.position(r, g);
      ASSERT_FALSE(inLake(p[0], p[1]));
      ++grass;
    }
  ASSERT_GT(grass, 100u);
  const Town town = layOutTown(scene.town, geo.elevationM, *classes, coast.wet());
  for (const auto& b : town.buildings)
    ASSERT_FALSE(inLake(b.x, b.y));
}
