#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
const Georeferenced& sample() {
  static const Scene scene = loadScene(test::sampleScene());
  static const Georeferenced g = Georeferencer(scene.georeference).run();
  return g;
}

fs::path writeScene(const std::string& name, const std::string& toml) {
  const fs::path dir = test::freshDir(name);
  test::writeFile(dir / "scene.toml", toml + test::kMinimalClasses);
  return dir / "scene.toml";
}

std::string samplePath(const char* f) {
  return (test::sampleDir() / f).string();
}
} // namespace

TEST(Georeference, extentIsTheOverlapOfDemAndImage) {
  const geo::RasterSource img = geo::RasterSource::open(samplePath("landsat8_rgb.tif"));
  const geo::LonLatBox b = img.boundsLonLat(); // the DEM tiles contain the whole image
  EXPECT_NEAR(sample().extent.west, b.west, 1e-9);
  EXPECT_NEAR(sample().extent.east, b.east, 1e-9);
  EXPECT_NEAR(sample().extent.south, b.south, 1e-9);
  EXPECT_NEAR(sample().extent.north, b.north, 1e-9);
  EXPECT_NEAR(sample().frame.originLat(), 0.5 * (b.south + b.north), 1e-9);
}

TEST(Georeference, gridCoversTheExtentAtThirtyMetres) {
  const geo::GridSpec& g = sample().elevationM.spec();
  EXPECT_EQ(g.cellM, 30.0);
  // ~7.9 x 7.4 km (the lon/lat box of a UTM rectangle is a little larger).
  EXPECT_NEAR(g.widthM(), 7890, 60);
  EXPECT_NEAR(g.heightM(), 7380, 60);
  for (const auto& [lon, lat] : {std::pair{sample().extent.west, sample().extent.south},
                                 std::pair{sample().extent.east, sample().extent.north}}) {
    const geo::LocalXY p = sample().frame.toLocal(lat, lon);
    EXPECT_TRUE(g.contains(p.x, p.y));
  }
  EXPECT_EQ(sample().dem.nodataFilled, 0u);
}

// Against GDAL's own warp of the same tiles onto the Landsat grid (PROVENANCE.md):
// the same heights at the same places, so the frame is neither shifted nor flipped.
TEST(Georeference, localDemAgreesWithGdalwarpOfTheSameTiles) {
  const geo::RasterSource ref = geo::RasterSource::open(samplePath("dem_srtm3_utm36n_30m.tif"));
  const auto& z = sample().elevationM;
  double sumAbs = 0;
  int n = 0;
  for (int r = 5; r < z.height() - 5; r += 7)
    for (int c = 5; c < z.width() - 5; c += 7) {
      const geo::LonLat ll = sample().frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const auto v = ref.valueAt(ll.lon, ll.lat);
      if (!v || *v < -1000) continue;
      sumAbs += std::abs(*v - z(c, r));
      ++n;
    }
  ASSERT_GT(n, 800);
  // Both are bilinear from a 90 m grid, sampled up to 15 m apart on slopes.
  EXPECT_LT(sumAbs / n, 1.5);
  EXPECT_NEAR(sample().dem.maxM, 355.0, 5.0);
  EXPECT_NEAR(sample().dem.minM, -3.0, 5.0);
}

TEST(Georeference, imageIsCoRegisteredAndItsNodataIsMasked) {
  ASSERT_TRUE(sample().image);
  const ImageLayer& img = *sample().image;
  EXPECT_EQ(img.rgb.spec(), sample().elevationM.spec()); // 30 m image on a 30 m grid
  const geo::RasterSource ref = geo::RasterSource::open(samplePath("landsat8_rgb.tif"));
  double sumAbs = 0;
  int n = 0, masked = 0;
  for (int r = 0; r < img.rgb.height(); r += 3)
    for (int c = 0; c < img.rgb.width(); c += 3) {
      const geo::LonLat ll =
          sample().frame.toLonLat(img.rgb.spec().centreX(c), img.rgb.spec().centreY(r));
      const auto v = ref.valueAt(ll.lon, ll.lat, 1);
      if (!v || *v == 0) {
        masked += img.valid(c, r) ? 0 : 1;
        continue;
      }
      if (!img.valid(c, r)) continue; // bilinear edge of a wedge
      sumAbs += std::abs(*v - img.rgb(c, r).r);
      ++n;
    }
  ASSERT_GT(n, 5000);
  EXPECT_LT(sumAbs / n, 12.0); // bilinear vs nearest on 8-bit urban texture
  EXPECT_GT(masked, 100);      // the wedges and the corners outside the image
  EXPECT_LT(img.validPixels, img.rgb.values().size());
}

TEST(Georeference, utmFrameGivesTheSameTerrain) {
  const fs::path p =
      writeScene("geo_utm", "[dem]\npaths = [\"" + samplePath("srtm3_tiles/N32E034.hgt") +
                                "\", \"" + samplePath("srtm3_tiles/N32E035.hgt") +
                                "\"]\n[image]\npath = \"" + samplePath("landsat8_rgb.tif") +
                                "\"\n[frame]\nprojection = \"utm\"\ncell_m = 30\n");
  const Scene s = loadScene(p);
  const Georeferenced g = Georeferencer(s.georeference).run();
  EXPECT_EQ(g.frame.utmZone(), 36);
  // The same heights at the same places, though the two grids are rotated ~1.1°.
  const auto& z = sample().elevationM;
  double sumAbs = 0;
  int n = 0;
  for (int r = 10; r < z.height() - 10; r += 5)
    for (int c = 10; c < z.width() - 10; c += 5) {
      const geo::LonLat ll = sample().frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      const geo::LocalXY u = g.frame.toLocal(ll.lat, ll.lon);
      sumAbs += std::abs(geo::sampleBilinear(g.elevationM, u.x, u.y) - z(c, r));
      ++n;
    }
  EXPECT_LT(sumAbs / n, 1.0);
}

TEST(Georeference, syntheticTerrainNeedsNoFilesAndHasNoImage) {
  const fs::path p = writeScene(
      "geo_synthetic", "[scene]\nseed = 5\n[synthetic]\norigin_lat = 43.5\norigin_lon = 16.4\n"
                       "width = 128\nheight = 96\ncell_m = 20\nisland_falloff = 0.3\n");
  const Georeferenced g = Georeferencer(loadScene(p).georeference).run();
  EXPECT_FALSE(g.image);
  EXPECT_EQ(g.elevationM.width(), 128);
  EXPECT_NEAR(g.frame.originLat(), 43.5, 1e-12);
  EXPECT_LT(g.elevationM(0, 0), 0.0f);
  EXPECT_GT(g.dem.maxM, 50.0);
  EXPECT_TRUE(g.extent.west < 16.4 && g.extent.east > 16.4);
}

TEST(Georeference, asciiGridAndWorldFileImagesAreRead) {
  geo::initGdal();
  const fs::path dir = test::freshDir("geo_formats");
  // ESRI ASCII grid without a .prj: the scene names its CRS.
  GDALDatasetH dem = GDALOpen(samplePath("dem_srtm3_wgs84.tif").c_str(), GA_ReadOnly);
  GDALClose(GDALCreateCopy(GDALGetDriverByName("AAIGrid"), (dir / "dem.asc").c_str(), dem, FALSE,
                           nullptr, nullptr, nullptr));
  GDALClose(dem);
  fs::remove(dir / "dem.prj");
  // PNG with a world file (.wld): georeferenced, but without a CRS.
  GDALDatasetH img = GDALOpen(samplePath("landsat8_rgb.tif").c_str(), GA_ReadOnly);
  const char* opts[] = {"WORLDFILE=YES", nullptr};
  GDALClose(GDALCreateCopy(GDALGetDriverByName("PNG"), (dir / "img.png").c_str(), img, FALSE,
                           const_cast<char**>(opts), nullptr, nullptr));
  GDALClose(img);
  fs::remove(dir / "img.png.aux.xml");
  test::writeFile(dir / "scene.toml",
                  "[dem]\npath = \"dem.asc\"\ncrs = \"EPSG:4326\"\n"
                  "[image]\npath = \"img.png\"\ncrs = \"EPSG:32636\"\nnodata = 0\n"
                  "[frame]\ncell_m = 30\n" +
                      std::string(test::kMinimalClasses));
  const Georeferenced g = Georeferencer(loadScene(dir / "scene.toml").georeference).run();
  EXPECT_EQ(g.elevationM.spec(), sample().elevationM.spec());
  double maxDiff = 0;
  for (std::size_t i = 0; i < g.elevationM.values().size(); ++i)
    maxDiff = std::max(
        maxDiff, double(std::abs(g.elevationM.values()[i] - sample().elevationM.values()[i])));
  EXPECT_LT(maxDiff, 1e-3); // the same heights, read through another driver
  ASSERT_TRUE(g.image);
  EXPECT_EQ(g.image->validPixels, sample().image->validPixels);
}

TEST(Georeference, plainImageWithCornersFromTheScene) {
  geo::initGdal();
  const fs::path dir = test::freshDir("geo_plain");
  GDALDatasetH img = GDALOpen(samplePath("preview_landsat8_rgb.png").c_str(), GA_ReadOnly);
  ASSERT_TRUE(img);
  GDALClose(img);
  test::writeFile(dir / "scene.toml",
                  "[dem]\npath = \"" + samplePath("dem_srtm3_wgs84.tif") +
                      "\"\n[image]\npath = \"" + samplePath("preview_landsat8_rgb.png") +
                      "\"\nbounds_lonlat = [34.95, 32.79, 35.01, 32.84]\n" + test::kMinimalClasses);
  const Georeferenced g = Georeferencer(loadScene(dir / "scene.toml").georeference).run();
  EXPECT_NEAR(g.extent.west, 34.95, 1e-9);
  EXPECT_NEAR(g.extent.north, 32.84, 1e-9);
  ASSERT_TRUE(g.image);
}

// A 150,000² raster of real heights (the sample's SRTM at ~5 cm pixels, a VRT)
// is read at the scene grid's resolution: the warp reads a decimated window,
// never the 2.25e10 pixels, and gives the heights of the coarse source.
TEST(Georeference, aHugeFineRasterIsReadAtTheGridsResolution) {
  geo::initGdal();
  const fs::path dir = test::freshDir("geo_huge");
  std::vector<std::string> tiles = {samplePath("srtm3_tiles/N32E034.hgt"),
                                    samplePath("srtm3_tiles/N32E035.hgt")};
  std::vector<const char*> names;
  for (const auto& t : tiles)
    names.push_back(t.c_str());
  GDALDatasetH mosaic = GDALBuildVRT((dir / "tiles.vrt").c_str(), int(names.size()), nullptr,
                                     names.data(), nullptr, nullptr);
  ASSERT_TRUE(mosaic);
  const char* args[] = {"-of",    "VRT",     "-r",      "bilinear", "-projwin",
                        "34.939", "32.8453", "35.0233", "32.7788",  "-outsize",
                        "150000", "150000",  nullptr};
  GDALTranslateOptions* to = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
  GDALDatasetH fine = GDALTranslate((dir / "fine.vrt").c_str(), mosaic, to, nullptr);
  GDALTranslateOptionsFree(to);
  ASSERT_TRUE(fine);
  EXPECT_EQ(GDALGetRasterXSize(fine), 150000);
  GDALClose(fine);
  GDALClose(mosaic);
  const std::string frame = "[frame]\ncell_m = 30\nextent_lonlat = [34.95, 32.79, 35.01, 32.835]\n";
  const Scene coarse = loadScene(writeScene(
      "geo_huge_ref", "[dem]\npath = \"" + (dir / "tiles.vrt").string() + "\"\n" + frame));
  const Scene huge = loadScene(writeScene(
      "geo_huge_vrt", "[dem]\npath = \"" + (dir / "fine.vrt").string() + "\"\n" + frame));
  const Georeferenced a = Georeferencer(coarse.georeference).run();
  const Georeferenced b = Georeferencer(huge.georeference).run();
  ASSERT_EQ(a.elevationM.spec(), b.elevationM.spec());
  double sumAbs = 0;
  for (std::size_t i = 0; i < a.elevationM.values().size(); ++i)
    sumAbs += std::abs(a.elevationM.values()[i] - b.elevationM.values()[i]);
  // Both are the same 90 m heights; the fine one is averaged over 30 m first.
  EXPECT_LT(sumAbs / double(a.elevationM.values().size()), 1.0);
  EXPECT_GT(b.dem.maxM, 300.0);
}

// Issue 39: a 150,000 x 150,000 Float32 GeoTIFF over the sample's extent
// (5 cm pixels), 1024 x 1024 tiles, every tile absent but 5 x 5 of them at
// 100 m (written with SPARSE_OK: absent tiles read as 0). Read at the 30 m grid without
// touching the absent tiles (bench georeferenceSparseTiff: 44.6 s before,
// 0.3 s): 100 m under the present tiles, 0 elsewhere.
TEST(Georeference, aSparseGeoTiffIsReadAtTheGridsResolutionWithItsAbsentTilesAsZero) {
  geo::initGdal();
  const fs::path dir = test::freshDir("geo_sparse");
  const fs::path tif = dir / "sparse.tif";
  const char* options[] = {"TILED=YES",      "BLOCKXSIZE=1024", "BLOCKYSIZE=1024",
                           "SPARSE_OK=TRUE", "BIGTIFF=YES",     nullptr};
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("GTiff"), tif.c_str(), 150000, 150000, 1,
                               GDT_Float32, const_cast<char**>(options));
  ASSERT_TRUE(ds);
  const double dx = (35.0233 - 34.939) / 150000, dy = (32.8453 - 32.7788) / 150000;
  const double gt[6] = {34.939, dx, 0, 32.8453, 0, -dy};
  GDALSetGeoTransform(ds, const_cast<double*>(gt));
  OGRSpatialReference wgs;
  wgs.SetWellKnownGeogCS("WGS84");
  GDALSetSpatialRef(ds, OGRSpatialReference::ToHandle(&wgs));
  std::vector<float> block(1024 * 1024, 100.0f);
  for (int by = 72; by < 77; ++by)
    for (int bx = 72; bx < 77; ++bx)
      ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Write, bx * 1024, by * 1024, 1024, 1024,
                             block.data(), 1024, 1024, GDT_Float32, 0, 0),
                CE_None);
  GDALClose(ds);
  EXPECT_LT(fs::file_size(tif), 110u << 20); // sparse: 25 tiles of 4 MB and the index
  const Scene s = loadScene(writeScene("geo_sparse_scene", "[dem]\npath = \"" + tif.string() +
                                                               "\"\n[frame]\ncell_m = 30\n"));
  const Georeferenced g = Georeferencer(s.georeference).run();
  // The present tiles' square in the frame, 45 m in from its edges.
  const geo::LocalXY a = g.frame.toLocal(32.8453 - 72 * 1024 * dy, 34.939 + 72 * 1024 * dx),
                     b = g.frame.toLocal(32.8453 - 77 * 1024 * dy, 34.939 + 77 * 1024 * dx);
  const geo::GridSpec& grid = g.elevationM.spec();
  std::size_t inside = 0, outside = 0;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c) {
      const double x = grid.centreX(c), y = grid.centreY(r);
      const float z = g.elevationM(c, r);
      if (x > a.x + 45 && x < b.x - 45 && y < a.y - 45 && y > b.y + 45) {
        ++inside;
        EXPECT_NEAR(z, 100.0f, 1e-3) << c << " " << r;
      } else if (x < a.x - 45 || x > b.x + 45 || y > a.y + 45 || y < b.y - 45) {
        ++outside;
        ASSERT_NEAR(z, 0.0f, 1e-3) << c << " " << r;
      }
    }
  EXPECT_GE(inside, 25u);
  EXPECT_GT(outside, 10000u);
  fs::remove(tif); // 100 MB of test data
}

namespace {
// The sample's DEM given other corners (gdal_translate -a_ullr).
fs::path movedDem(const fs::path& dir, const std::string& name, const char* ullr[4]) {
  geo::initGdal();
  GDALDatasetH src = GDALOpen(samplePath("dem_srtm3_wgs84.tif").c_str(), GA_ReadOnly);
  const char* args[] = {"-a_ullr", ullr[0], ullr[1], ullr[2], ullr[3], nullptr};
  GDALTranslateOptions* to = GDALTranslateOptionsNew(const_cast<char**>(args), nullptr);
  const fs::path out = dir / name;
  GDALClose(GDALTranslate(out.c_str(), src, to, nullptr));
  GDALTranslateOptionsFree(to);
  GDALClose(src);
  return out;
}
} // namespace

// A lon/lat DEM across the antimeridian (179.9°..180.1°) is read whole: its
// east half is not lost beyond 180° (and filled as a flat plateau).
TEST(Georeference, aDemAcrossTheAntimeridianIsReadWhole) {
  const fs::path dir = test::freshDir("geo_antimeridian");
  const char* ullr[4] = {"179.9", "32.9", "180.1", "32.7"};
  const fs::path dem = movedDem(dir, "across.tif", ullr);
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" + dem.string() + "\"\n");
  Georeferenced g = Georeferencer(loadScene(dir / "s.toml").georeference).run();
  EXPECT_EQ(g.dem.nodataCells + g.dem.outsideCells, 0u);
  const geo::RasterSource src = geo::RasterSource::open(dem.string());
  const auto& z = g.elevationM;
  double sumAbs = 0;
  int n = 0, east = 0;
  for (int r = 3; r < z.height() - 3; r += 4)
    for (int c = 3; c < z.width() - 3; c += 4) {
      geo::LonLat ll = g.frame.toLonLat(z.spec().centreX(c), z.spec().centreY(r));
      if (ll.lon < 0) ll.lon += 360.0, ++east; // GDAL's raster runs on past 180°
      const auto v = src.valueAt(ll.lon, ll.lat);
      ASSERT_TRUE(v) << ll.lon << " " << ll.lat;
      sumAbs += std::abs(*v - z(c, r));
      ++n;
    }
  EXPECT_GT(east, n / 3);
  EXPECT_LT(sumAbs / n, 15.0); // nearest pixel against bilinear on 130 m cells
}

// Near a pole a lon/lat DEM's east-west spacing shrinks to centimetres: the
// default cell follows the coarser spacing there instead of building a grid of
// tens of millions of cells (which ran for hours).
TEST(Georeference, aDemNearAPoleGetsASensibleDefaultCell) {
  const fs::path dir = test::freshDir("geo_pole");
  const char* ullr[4] = {"34.9", "89.99", "35.1", "89.79"};
  const fs::path dem = movedDem(dir, "polar.tif", ullr);
  test::writeFile(dir / "s.toml", "[dem]\npath = \"" + dem.string() + "\"\n");
  const Georeferencer g(loadScene(dir / "s.toml").georeference);
  EXPECT_GT(g.plan().demGrid.cellM, 20.0);
  EXPECT_LT(g.plan().demGrid.cells(), 100000u);
}

// A grid whose side would overflow an int is refused with the limit's key,
// before any size is computed in int.
TEST(Georeference, aGridTooLargeToCountIsRefusedNamingTheLimit) {
  const fs::path dir = test::freshDir("geo_world");
  const char* ullr[4] = {"-180", "85", "180", "-85"};
  const fs::path dem = movedDem(dir, "world.tif", ullr);
  test::writeFile(dir / "s.toml",
                  "[dem]\npath = \"" + dem.string() + "\"\n[frame]\ncell_m = 0.01\n");
  try {
    Georeferencer g(loadScene(dir / "s.toml").georeference);
    ADD_FAILURE() << "accepted a grid of " << g.plan().demGrid.cells() << " cells";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.toml limits.max_cells"), std::string::npos) << e.what();
  }
}
