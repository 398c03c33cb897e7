// The DEM's nodata: sea where it is sea (edge holes with a low rim, holes the
// image calls water beside the sea), filled land where it is a void on land.
// Every DEM here is the sample's SRTM with holes cut into it by GDAL.
#include "geo/error.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <functional>
#include <gdal_priv.h>
#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

constexpr float kNodata = -9999.0f;

// The sample's 3" SRTM (145 x 145 pixels, Int16) as floats.
struct Dem {
  int w = 0, h = 0;
  std::vector<float> z;
  double gt[6] = {};
  std::string wkt;
  float& at(int c, int r) { return z[std::size_t(r) * w + c]; }
};

Dem readSampleDem() {
  GDALAllRegister();
  Dem d;
  auto* ds = GDALDataset::Open((test::sampleDir() / "dem_srtm3_wgs84.tif").c_str(), GDAL_OF_RASTER);
  EXPECT_NE(ds, nullptr);
  d.w = ds->GetRasterXSize(), d.h = ds->GetRasterYSize();
  d.z.resize(std::size_t(d.w) * d.h);
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, d.w, d.h, d.z.data(), d.w, d.h,
                                           GDT_Float32, 0, 0),
            CE_None);
  ds->GetGeoTransform(d.gt);
  d.wkt = ds->GetProjectionRef();
  GDALClose(ds);
  return d;
}

fs::path writeDem(const Dem& d, const fs::path& p, std::optional<float> nodata = kNodata) {
  auto* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  auto* ds = drv->Create(p.c_str(), d.w, d.h, 1, GDT_Float32, nullptr);
  EXPECT_NE(ds, nullptr);
  double gt[6];
  std::copy(d.gt, d.gt + 6, gt);
  ds->SetGeoTransform(gt);
  ds->SetProjection(d.wkt.c_str());
  if (nodata) ds->GetRasterBand(1)->SetNoDataValue(*nodata);
  EXPECT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Write, 0, 0, d.w, d.h, const_cast<float*>(d.z.data()),
                                           d.w, d.h, GDT_Float32, 0, 0),
            CE_None);
  GDALClose(ds);
  return p;
}

struct Built {
  Georeferenced geo;
  std::optional<Classification> classes;
  std::vector<std::string> warnings;
  classify::Coast coast;
};

Built build(const fs::path& sceneFile) {
  const Scene scene = loadScene(sceneFile);
  Built b;
  b.geo = Georeferencer(scene.georeference).run();
  b.classes = classifyImage(scene.classify, b.geo);
  b.warnings = resolveDem(scene.dem, b.geo, b.classes);
  b.coast = reconstructCoastline(scene.sea, b.geo, b.classes);
  return b;
}

// A DEM-only scene (no image: only the rim decides) on `dem`.
fs::path demScene(const fs::path& dir, const fs::path& dem, const std::string& demExtra = "") {
  test::writeFile(dir / "scene.toml", "[scene]\npreset = \"none\"\n[dem]\npath = \"" +
                                          dem.string() + "\"\n" + demExtra + "\n[mesh]\n");
  return dir / "scene.toml";
}

// The full sample (image and classes) on `dem` instead of its SRTM tiles.
fs::path imageScene(const fs::path& dir, const fs::path& dem) {
  std::string s = test::sampleSceneText(false);
  const auto a = s.find("paths = [", s.find("[dem]"));
  const auto b = s.find('\n', a);
  s.replace(a, b - a, "path = \"" + dem.string() + "\"");
  test::writeFile(dir / "scene.toml", s);
  return dir / "scene.toml";
}

// The DEM's sea (<= 0 m) as nodata: how clipped coastal DTMs ship.
Dem seaAsNodata() {
  Dem d = readSampleDem();
  for (float& v : d.z)
    if (v <= 0.0f) v = kNodata;
  return d;
}

double seaCells(const classify::Coast& c) {
  double n = 0;
  for (auto v : c.sea.values())
    n += v;
  return n;
}

} // namespace

TEST(DemNodata, seaGivenAsNodataStaysSeaAndTheIslandKeepsItsArea) {
  const fs::path dir = test::freshDir("dem_nodata_sea");
  fs::create_directories(dir / "r");
  fs::create_directories(dir / "n");
  const Built ref = build(demScene(dir / "r", writeDem(readSampleDem(), dir / "srtm.tif")));
  const Built b = build(demScene(dir / "n", writeDem(seaAsNodata(), dir / "sea_nodata.tif")));
  ASSERT_GT(ref.coast.landAreaM2, 1e6);
  // Filled by interpolation, the sea became land (the bug): now it is sea.
  EXPECT_NEAR(b.coast.landAreaM2, ref.coast.landAreaM2, 0.03 * ref.coast.landAreaM2);
  EXPECT_NEAR(seaCells(b.coast), seaCells(ref.coast), 0.03 * seaCells(ref.coast));
  EXPECT_GT(b.geo.dem.nodataSeaCells, b.geo.elevationM.values().size() / 5);
  // Inland pixels at or below 0 m (the Kishon's mouth, quarries) are voids on land.
  EXPECT_LT(b.geo.dem.nodataFilled, b.geo.dem.nodataSeaCells / 50);
  EXPECT_TRUE(b.warnings.empty());
  std::size_t seaAsLand = 0;
  for (std::size_t i = 0; i < b.geo.demSea.values().size(); ++i)
    if (b.geo.demSea.values()[i]) {
      seaAsLand += b.coast.sea.values()[i] == 0; // pockets under sea.min_area_m2 merge
      ASSERT_FLOAT_EQ(b.geo.elevationM.values()[i], 0.5f - 1.0f); // 1 m under sea_level_m
    }
  EXPECT_LT(seaAsLand, b.geo.dem.nodataSeaCells / 100);
}

TEST(DemNodata, nodataIsFillMakesTheOldLandAndSaysSo) {
  const fs::path dir = test::freshDir("dem_nodata_fill");
  const fs::path dem = writeDem(seaAsNodata(), dir / "sea_nodata.tif");
  const Built sea = build(demScene(dir, dem));
  fs::create_directories(dir / "f");
  const Built fill = build(demScene(dir / "f", dem, "nodata_is = \"fill\"\n"));
  EXPECT_GT(fill.coast.landAreaM2, 1.5 * sea.coast.landAreaM2);
  EXPECT_EQ(fill.geo.dem.nodataSeaCells, 0u);
  EXPECT_EQ(fill.geo.dem.nodataFilled, sea.geo.dem.nodataSeaCells + sea.geo.dem.nodataFilled);
  ASSERT_EQ(fill.warnings.size(), 1u);
  EXPECT_NE(fill.warnings[0].find("nodata_is = \"sea\""), std::string::npos) << fill.warnings[0];
  fs::create_directories(dir / "s");
  const Built all = build(demScene(dir / "s", dem, "nodata_is = \"sea\"\n"));
  EXPECT_EQ(all.geo.dem.nodataSeaCells, sea.geo.dem.nodataSeaCells + sea.geo.dem.nodataFilled);
  EXPECT_EQ(all.geo.dem.nodataFilled, 0u);
}

TEST(DemNodata, voidsOnLandAreFilledEvenWhereTheyTouchTheSceneEdge) {
  Dem d = seaAsNodata();
  // An interior void on the Carmel, and one on the highest stretch of the edge.
  auto punch = [&](int c0, int r0, int n) {
    for (int r = r0; r < r0 + n; ++r)
      for (int c = c0; c < c0 + n; ++c)
        d.at(c, r) = kNodata;
  };
  int bestC = 0, bestR = 0;
  float best = -1e9f, rimLo = 1e9f, rimHi = -1e9f;
  for (int r = 20; r < d.h - 20; ++r)
    for (int c = 20; c < d.w - 20; ++c)
      if (d.at(c, r) > best) best = d.at(c, r), bestC = c, bestR = r;
  ASSERT_GT(best, 150.0f);
  for (int r = bestR - 4; r <= bestR + 4; ++r)
    for (int c = bestC - 4; c <= bestC + 4; ++c)
      if (std::abs(r - bestR) == 4 || std::abs(c - bestC) == 4)
        rimLo = std::min(rimLo, d.at(c, r)), rimHi = std::max(rimHi, d.at(c, r));
  punch(bestC - 3, bestR - 3, 7);
  int edgeR = 0;
  float edgeBest = -1e9f;
  for (int r = 5; r < d.h - 10; ++r) // the east edge: the Carmel's inland side
    if (d.at(d.w - 1, r) > edgeBest) edgeBest = d.at(d.w - 1, r), edgeR = r;
  ASSERT_GT(edgeBest, 50.0f);
  punch(d.w - 5, edgeR - 2, 5);

  const fs::path dir = test::freshDir("dem_nodata_voids");
  const Built b = build(demScene(dir, writeDem(d, dir / "voids.tif")));
  EXPECT_GT(b.geo.dem.nodataFilled, 30u);
  const auto& z = b.geo.elevationM;
  std::size_t seaOnHigh = 0, onHigh = 0;
  double lo = 1e9, hi = -1e9;
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      const geo::LonLat ll = b.geo.frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const double pc = (ll.lon - d.gt[0]) / d.gt[1], pr = (ll.lat - d.gt[3]) / d.gt[5];
      if (pc >= d.w - 5 && pc < d.w && pr >= edgeR - 2 && pr < edgeR + 3)
        ++onHigh, seaOnHigh += b.coast.sea(c, r);
      if (pc >= bestC - 2 && pc < bestC + 3 && pr >= bestR - 2 && pr < bestR + 3)
        lo = std::min(lo, double(z(c, r))), hi = std::max(hi, double(z(c, r)));
    }
  EXPECT_GT(onHigh, 10u);
  EXPECT_EQ(seaOnHigh, 0u) << "the void on the edge's high ground became sea";
  ASSERT_LT(lo, hi);
  EXPECT_GE(lo, rimLo - 1.0); // inverse-distance fill stays within its rim
  EXPECT_LE(hi, rimHi + 1.0);
}

TEST(DemNodata, anInteriorHoleTheImageCallsWaterBesideTheSeaIsSea) {
  // A harbour-like hole: DEM sea pixels next to the shore, ringed by valid
  // cells (so no edge), inside the Landsat image.
  Dem d = readSampleDem();
  int hc = -1, hr = -1;
  const int n = 5;
  for (int r = 30; r < d.h - 30 && hc < 0; ++r)
    for (int c = 30; c < d.w - 30 && hc < 0; ++c) {
      bool allSea = true;
      int land = 0;
      for (int rr = r - 1; rr <= r + n; ++rr)
        for (int cc = c - 1; cc <= c + n; ++cc) {
          const bool ring = rr == r - 1 || rr == r + n || cc == c - 1 || cc == c + n;
          if (!ring)
            allSea = allSea && d.at(cc, rr) <= 0.0f;
          else
            land += d.at(cc, rr) > 3.0f;
        }
      if (allSea && land >= 3) hc = c, hr = r;
    }
  ASSERT_GE(hc, 0);
  for (int r = hr; r < hr + n; ++r)
    for (int c = hc; c < hc + n; ++c)
      d.at(c, r) = kNodata;
  const fs::path dir = test::freshDir("dem_nodata_harbour");
  const fs::path dem = writeDem(d, dir / "harbour.tif");
  fs::create_directories(dir / "i");
  const Built withImage = build(imageScene(dir / "i", dem));
  EXPECT_GT(withImage.geo.dem.nodataSeaCells, 4u);
  EXPECT_EQ(withImage.geo.dem.nodataFilled, 0u);
  // Without the image the same hole is an interior void: filled.
  fs::create_directories(dir / "d");
  const Built noImage = build(demScene(dir / "d", dem));
  EXPECT_EQ(noImage.geo.dem.nodataSeaCells, 0u);
  EXPECT_GT(noImage.geo.dem.nodataFilled, 4u);
}

TEST(DemNodata, implausibleHeightsAreAnErrorOrNodataNeverACrash) {
  Dem d = readSampleDem();
  for (int r = 60; r < 64; ++r)
    for (int c = 60; c < 64; ++c)
      d.at(c, r) = -3.4e38f; // a float nodata the file does not declare
  const fs::path dir = test::freshDir("dem_implausible");
  const fs::path dem = writeDem(d, dir / "undeclared.tif", std::nullopt);
  try {
    build(demScene(dir, dem));
    ADD_FAILURE() << "accepted -3.4e38 m";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("undeclared.tif"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond +-12000 m"), std::string::npos) << m;
    EXPECT_NE(m.find("implausible"), std::string::npos) << m;
  }
  fs::create_directories(dir / "n");
  const Built b = build(demScene(dir / "n", dem, "implausible = \"nodata\"\n"));
  EXPECT_GT(b.geo.dem.implausibleCells, 10u);
  EXPECT_GT(b.geo.dem.nodataFilled, 10u);
  EXPECT_LT(b.geo.dem.maxM, 1000.0);
  EXPECT_GT(b.geo.dem.minM, -100.0);
  // And the whole command: exit 2 naming the key, then a bundle with nodata.
  const auto r = test::runMacchia(
      {"build", (dir / "scene.toml").string(), "-o", (dir / "out").string(), "--no-cache", "-q"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("implausible"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}
