#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "geo/rgb_image.hpp"
#include "support/test_support.hpp"

#include <cpl_conv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace macchia;
using namespace macchia::geo;

namespace {
std::string tile(const char* name) {
  return (test::sampleDir() / "srtm3_tiles" / name).string();
}

// GDAL's own lon/lat extent of a raster (what `gdalinfo -json` prints).
LonLatBox gdalWgs84Extent(const std::string& path) {
  initGdal();
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  const char* args[] = {"-json", nullptr};
  GDALInfoOptions* o = GDALInfoOptionsNew(const_cast<char**>(args), nullptr);
  char* text = GDALInfo(ds, o);
  GDALInfoOptionsFree(o);
  GDALClose(ds);
  const auto j = nlohmann::json::parse(text);
  CPLFree(text);
  LonLatBox b{180, 90, -180, -90};
  for (const auto& p : j["wgs84Extent"]["coordinates"][0]) {
    b.west = std::min(b.west, p[0].get<double>());
    b.east = std::max(b.east, p[0].get<double>());
    b.south = std::min(b.south, p[1].get<double>());
    b.north = std::max(b.north, p[1].get<double>());
  }
  return b;
}

void expectSameBox(const LonLatBox& a, const LonLatBox& b, double tol) {
  EXPECT_NEAR(a.west, b.west, tol);
  EXPECT_NEAR(a.east, b.east, tol);
  EXPECT_NEAR(a.south, b.south, tol);
  EXPECT_NEAR(a.north, b.north, tol);
}
} // namespace

TEST(RasterSource, sampleBoundsEqualGdalsWithinAMicrodegree) {
  for (const char* f : {"landsat8_rgb.tif", "dem_srtm3_wgs84.tif", "dem_srtm3_utm36n_30m.tif",
                        "srtm3_tiles/N32E034.hgt"}) {
    const std::string path = (test::sampleDir() / f).string();
    SCOPED_TRACE(f);
    expectSameBox(RasterSource::open(path).boundsLonLat(), gdalWgs84Extent(path), 1e-6);
  }
}

TEST(RasterSource, srtmTileIsReadWithItsNativeGrid) {
  const RasterSource s = RasterSource::open(tile("N32E034.hgt"));
  EXPECT_EQ(s.width(), 1201);
  EXPECT_EQ(s.height(), 1201);
  EXPECT_EQ(s.epsg().value_or(0), 4326);
  EXPECT_EQ(s.dataType(), "Int16");
  const LonLatBox b = s.boundsLonLat();
  EXPECT_NEAR(b.west, 34.0 - 0.5 / 1200, 1e-9);
  EXPECT_NEAR(b.north, 33.0 + 0.5 / 1200, 1e-9);
  const auto m = s.pixelSizeMeters();
  EXPECT_NEAR(m[1], 92.4, 0.5); // 3 arc-seconds of latitude
  EXPECT_NEAR(m[0], 78.0, 1.0); // shrunk by cos(32.5°)
}

TEST(RasterSource, twoTilesMosaicToExactly2401By1201Cells) {
  const RasterSource m = RasterSource::mosaic({tile("N32E034.hgt"), tile("N32E035.hgt")});
  EXPECT_EQ(m.width(), 2401); // the tiles share the 35°E column
  EXPECT_EQ(m.height(), 1201);
  const LonLatBox b = m.boundsLonLat();
  EXPECT_NEAR(b.west, 34.0 - 0.5 / 1200, 1e-9);
  EXPECT_NEAR(b.east, 36.0 + 0.5 / 1200, 1e-9);
}

TEST(RasterSource, mosaicHeightsOnBothSidesOfTheSeamEqualTheSourceTiles) {
  const RasterSource west = RasterSource::open(tile("N32E034.hgt"));
  const RasterSource east = RasterSource::open(tile("N32E035.hgt"));
  const RasterSource m = RasterSource::mosaic({tile("N32E034.hgt"), tile("N32E035.hgt")});
  int compared = 0;
  for (double lat = 32.70; lat <= 32.90; lat += 0.0125) {
    for (double dLon : {-0.01, -0.0025, -0.00083, 0.00083, 0.0025, 0.01}) {
      const double lon = 35.0 + dLon;
      const RasterSource& src = lon < 35.0 ? west : east;
      const auto expected = src.valueAt(lon, lat);
      ASSERT_TRUE(expected.has_value());
      EXPECT_EQ(m.valueAt(lon, lat).value(), *expected) << lon << " " << lat;
      ++compared;
    }
    // On the shared column both tiles hold the same height.
    EXPECT_EQ(west.valueAt(35.0, lat).value(), east.valueAt(35.0, lat).value());
    EXPECT_EQ(m.valueAt(35.0, lat).value(), west.valueAt(35.0, lat).value());
  }
  EXPECT_GT(compared, 90);
}

TEST(RasterSource, missingFileNamesTheFile) {
  SourceOptions o;
  o.what = "scene.toml dem";
  try {
    RasterSource::open("/nonexistent/N99E999.hgt", o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("scene.toml dem: file not found: /nonexistent/N99E999.hgt"),
        std::string::npos)
        << e.what();
  }
}

// 8-bit RGB is read straight into the packed grid: it must equal the float
// path (toRgbImage over readNativeBands), nodata rule included, on a picture
// with bands in any order, pixels nodata in all bands and in some.
TEST(RasterSource, byteRgbReadEqualsTheFloatPath) {
  initGdal();
  const auto dir = test::freshDir("byte_rgb");
  const int w = 301, h = 517; // more than two 256-row blocks
  for (const bool withNodata : {false, true}) {
    SCOPED_TRACE(withNodata ? "nodata" : "no nodata");
    const std::string path = (dir / (withNodata ? "nd.tif" : "plain.tif")).string();
    GDALDatasetH ds =
        GDALCreate(GDALGetDriverByName("GTiff"), path.c_str(), w, h, 4, GDT_Byte, nullptr);
    ASSERT_NE(ds, nullptr);
    const int nd[4] = {7, 250, 0, 3};
    for (int b = 1; b <= 4; ++b) {
      std::vector<std::uint8_t> v(std::size_t(w) * h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          std::uint8_t& p = v[std::size_t(y) * w + x];
          p = std::uint8_t((x * (b + 2) + y * (7 - b) + b * 40) & 255);
          if ((x + y) % 29 == 0) p = std::uint8_t(nd[b - 1]);     // nodata in every band
          if ((x * 3 + y) % 31 == b) p = std::uint8_t(nd[b - 1]); // in this band only
        }
      GDALRasterBandH band = GDALGetRasterBand(ds, b);
      ASSERT_EQ(GDALRasterIO(band, GF_Write, 0, 0, w, h, v.data(), w, h, GDT_Byte, 0, 0), CE_None);
      if (withNodata) GDALSetRasterNoDataValue(band, nd[b - 1]);
    }
    GDALClose(ds);
    SourceOptions o;
    o.what = "test";
    o.boundsLonLat = LonLatBox{0, 0, 1, 1};
    const RasterSource src = RasterSource::open(path, o);
    const std::vector<int> bands = {3, 1, 4};
    const RgbImage fast = readNativeRgb(src, bands, 0, 255);
    const RgbImage ref = toRgbImage(readNativeBands(src, bands), 0, 255);
    EXPECT_EQ(fast.validPixels, ref.validPixels);
    if (withNodata) {
      EXPECT_LT(ref.validPixels, std::size_t(w) * h);
    } else {
      EXPECT_EQ(ref.validPixels, std::size_t(w) * h);
    }
    EXPECT_TRUE(std::equal(fast.valid.values().begin(), fast.valid.values().end(),
                           ref.valid.values().begin()));
    EXPECT_TRUE(
        std::equal(fast.rgb.values().begin(), fast.rgb.values().end(), ref.rgb.values().begin()));
  }
}
