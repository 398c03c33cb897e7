#include "geo/raster_source.hpp"
#include "geo/terrain_params.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <gtest/gtest.h>

using namespace macchia::geo;

namespace {
Grid<float> plane(double gx, double gy, double cell) {
  Grid<float> g(GridSpec{40, 30, -200.0, 150.0, cell});
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      g(c, r) = float(100.0 + gx * g.spec().centreX(c) + gy * g.spec().centreY(r));
  return g;
}
} // namespace

TEST(TerrainParams, tiltedPlaneSlopeIsExactEverywhereIncludingTheBorder) {
  // z rises 0.25 m per metre east and falls 0.1 per metre north: float heights
  // keep the gradient exact only to ~1e-7, hence cells and gradients chosen so.
  const double gx = 0.25, gy = -0.125;
  const Grid<float> z = plane(gx, gy, 8.0);
  const TerrainParams t = computeTerrainParams(z);
  const double slope = std::atan(std::hypot(gx, gy)) * 180.0 / M_PI;
  // Downhill is west (-x) and north (+y): azimuth atan2(-gx, -gy).
  double aspect = std::atan2(-gx, -gy) * 180.0 / M_PI;
  if (aspect < 0) aspect += 360;
  for (int r = 0; r < z.height(); ++r)
    for (int c = 0; c < z.width(); ++c) {
      ASSERT_NEAR(t.slopeDeg(c, r), slope, 1e-6) << c << "," << r;
      ASSERT_NEAR(t.aspectDeg(c, r), aspect, 1e-4) << c << "," << r;
    }
}

TEST(TerrainParams, flatGroundHasZeroSlopeAndNoAspect) {
  const TerrainParams t = computeTerrainParams(Grid<float>(GridSpec{8, 8, 0, 80, 10}, 5.0f));
  for (float s : t.slopeDeg.values())
    EXPECT_EQ(s, 0.0f);
  for (float a : t.aspectDeg.values())
    EXPECT_TRUE(std::isnan(a));
}

TEST(TerrainParams, aspectFacesDownhill) {
  // Heights grow towards the north: the slope faces south (180°).
  const TerrainParams t = computeTerrainParams(plane(0.0, 0.5, 10.0));
  EXPECT_NEAR(t.aspectDeg(5, 5), 180.0, 1e-4);
  const TerrainParams e = computeTerrainParams(plane(-0.5, 0.0, 10.0)); // falls east
  EXPECT_NEAR(e.aspectDeg(5, 5), 90.0, 1e-4);
}

// Our slope equals gdaldem's (Horn) on a real DEM in the interior.
TEST(TerrainParams, slopeMatchesGdaldemOnTheSampleDem) {
  initGdal();
  // Appended, not "+": GCC 12 warns (-Warray-bounds, falsely) on literal + string at -O1.
  std::string path = MACCHIA_SAMPLES;
  path.append("/haifa_carmel/dem_srtm3_utm36n_30m.tif");
  GDALDatasetH ds = GDALOpen(path.c_str(), GA_ReadOnly);
  ASSERT_TRUE(ds);
  const int w = GDALGetRasterXSize(ds), h = GDALGetRasterYSize(ds);
  Grid<float> z(GridSpec{w, h, 0.0, h * 30.0, 30.0});
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(ds, 1), GF_Read, 0, 0, w, h, z.values().data(), w, h,
                         GDT_Float32, 0, 0),
            CE_None);
  const char* args[] = {"-of", "MEM", nullptr};
  GDALDEMProcessingOptions* o = GDALDEMProcessingOptionsNew(const_cast<char**>(args), nullptr);
  GDALDatasetH slope = GDALDEMProcessing("", ds, "slope", nullptr, o, nullptr);
  GDALDEMProcessingOptionsFree(o);
  ASSERT_TRUE(slope);
  std::vector<float> ref(std::size_t(w) * h);
  ASSERT_EQ(GDALRasterIO(GDALGetRasterBand(slope, 1), GF_Read, 0, 0, w, h, ref.data(), w, h,
                         GDT_Float32, 0, 0),
            CE_None);
  const TerrainParams t = computeTerrainParams(z);
  double maxDiff = 0;
  for (int r = 1; r < h - 1; ++r)
    for (int c = 1; c < w - 1; ++c)
      maxDiff = std::max(maxDiff, std::abs(double(t.slopeDeg(c, r)) - ref[std::size_t(r) * w + c]));
  EXPECT_LT(maxDiff, 1e-3);
  GDALClose(slope);
  GDALClose(ds);
}

// Aspects are from true north: in a UTM frame far from the central meridian a
// slope falling to true east reads 90°, though it falls a degree off grid east.
TEST(TerrainParams, aspectIsFromTrueNorthInAUtmFrame) {
  const LocalFrame f = LocalFrame::utm(32.8, 35.9); // zone 36: 2.9° east of its meridian
  const double gamma = f.gridNorthToTrueDeg(0, 0);
  ASSERT_GT(std::abs(gamma), 1.0);
  // True east, in grid terms: the azimuth 90° − gamma from grid north.
  const double az = (90.0 - gamma) * M_PI / 180.0;
  const double slope = 0.3;
  TerrainParams t = computeTerrainParams(plane(-slope * std::sin(az), -slope * std::cos(az), 10));
  EXPECT_NEAR(t.aspectDeg(20, 15), 90.0 - gamma, 1e-3);
  aspectToTrueNorth(t.aspectDeg, f);
  for (int r = 1; r < 29; r += 7)
    for (int c = 1; c < 39; c += 9)
      EXPECT_NEAR(t.aspectDeg(c, r), 90.0, 0.01) << c << "," << r;
  // Wrapping: a slope facing just west of true north stays in [0, 360).
  TerrainParams n = computeTerrainParams(plane(0.0, -0.5, 10)); // falls to grid north
  aspectToTrueNorth(n.aspectDeg, f);
  EXPECT_NEAR(n.aspectDeg(20, 15), std::fmod(gamma + 360.0, 360.0), 1e-3);
  EXPECT_GE(n.aspectDeg(20, 15), 0.0f);
  EXPECT_LT(n.aspectDeg(20, 15), 360.0f);
}
