#include "classify/coast.hpp"

#include <gtest/gtest.h>

using namespace macchia;
using namespace macchia::classify;

namespace {
// 40 x 30 cells of 10 m: sea (0 m) in the west, land rising to the east.
geo::Grid<float> slopeToSea() {
  geo::Grid<float> z(geo::GridSpec{40, 30, 0, 300, 10.0});
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 40; ++c)
      z(c, r) = c < 15 ? 0.0f : float((c - 14) * 2.0);
  return z;
}
} // namespace

TEST(Coast, seaIsTheLowAreaOnTheEdgeAndTheShoreRunsAtSeaLevel) {
  SeaSettings s;
  s.minAreaM2 = 0;
  const Coast c = reconstructCoast(slopeToSea(), std::nullopt, s);
  EXPECT_EQ(c.sea(0, 0), 1);
  EXPECT_EQ(c.sea(14, 10), 1);
  EXPECT_EQ(c.sea(15, 10), 0);
  EXPECT_NEAR(c.seaFraction, 15.0 / 40.0, 1e-9);
  ASSERT_EQ(c.land.size(), 1u);
  // The shore crosses between cell 14 (0 m) and 15 (2 m) where z = 0.5 m:
  // a quarter of the way from centre 14 (x = 145 m) to centre 15.
  int onShore = 0;
  for (const geo::LocalXY& p : c.land[0].outer.points)
    if (p.x < 399.9 && p.y > 1e-6 && p.y < 300 - 1e-6) {
      EXPECT_NEAR(p.x, 147.5, 1e-3);
      ++onShore;
    }
  EXPECT_GE(onShore, 29);
  EXPECT_NEAR(c.coastLengthM, 300.0, 1e-6); // the edge parts of the ring are not coast
  EXPECT_NEAR(c.landAreaM2, (400.0 - 147.5) * 300.0, 1e-3);
  EXPECT_GT(c.distanceToShoreM(39, 10), 200.0f);
  EXPECT_LT(c.distanceToShoreM(0, 10), -100.0f);
  EXPECT_EQ(c.classInfluence(14, 10), 0.0f);
  EXPECT_EQ(c.classInfluence(39, 10), 1.0f);
}

TEST(Coast, inlandDepressionIsLandUnlessTheImageSaysWater) {
  geo::Grid<float> z = slopeToSea();
  for (int r = 10; r < 20; ++r)
    for (int c = 25; c < 35; ++c)
      z(c, r) = -2.0f; // a pit below sea level, not on the edge
  SeaSettings s;
  s.minAreaM2 = 0;
  const Coast dry = reconstructCoast(z, std::nullopt, s);
  EXPECT_EQ(dry.sea(30, 15), 0);

  geo::Grid<std::uint8_t> classes(z.spec(), 1); // class 1: land
  for (int r = 10; r < 20; ++r)
    for (int c = 25; c < 35; ++c)
      classes(c, r) = 0; // class 0: water
  const ImageWater img{&classes, {true, false}};
  const Coast wet = reconstructCoast(z, img, s);
  EXPECT_EQ(wet.sea(30, 15), 1);
  EXPECT_EQ(wet.land.at(0).holes.size(), 1u);
  // Image land over the open sea makes it land: the image decides where it covers.
  geo::Grid<std::uint8_t> allLand(z.spec(), 1);
  const Coast reclaimed = reconstructCoast(z, ImageWater{&allLand, {true, false}}, s);
  EXPECT_EQ(reclaimed.sea(0, 0), 0);
}

// A rift below sea level that runs off the scene edge (the Jordan valley in
// the sample's SRTM tiles) is land when the DEM's sea is flat at sea level,
// as SRTM's is; on a topo-bathymetric DEM, with no flat sea anywhere, a low
// area on the edge is still sea.
TEST(Coast, aDryRiftOnTheEdgeIsLandBesideAFlatSeaButSeaFloorStaysSea) {
  geo::Grid<float> z = slopeToSea();
  for (int r = 12; r < 30; ++r) // reaches the south edge
    for (int c = 25; c < 35; ++c)
      z(c, r) = float(-150.0 - 10.0 * (r - 12));
  SeaSettings s;
  s.minAreaM2 = 0;
  const Coast rift = reconstructCoast(z, std::nullopt, s);
  EXPECT_EQ(rift.sea(30, 29), 0);
  EXPECT_EQ(rift.sea(30, 15), 0);
  EXPECT_EQ(rift.sea(0, 0), 1);
  EXPECT_NEAR(rift.seaFraction, 15.0 / 40.0, 1e-9);

  geo::Grid<float> bathy = z; // the sea floor falls away from the shore
  for (int r = 0; r < 30; ++r)
    for (int c = 0; c < 15; ++c)
      bathy(c, r) = float(-3.0 * (15 - c));
  const Coast floor = reconstructCoast(bathy, std::nullopt, s);
  EXPECT_EQ(floor.sea(0, 0), 1);
  EXPECT_EQ(floor.sea(30, 29), 1); // no flat sea to tell the rift from sea floor
}

TEST(Coast, smallIsletsAndPocketsMergeIntoTheirSurroundings) {
  geo::Grid<float> z = slopeToSea();
  z(5, 5) = 3.0f; // one-cell islet (100 m²)
  SeaSettings s;
  s.minAreaM2 = 500;
  const Coast c = reconstructCoast(z, std::nullopt, s);
  EXPECT_EQ(c.sea(5, 5), 1);
  EXPECT_EQ(c.land.size(), 1u);
  s.minAreaM2 = 0;
  EXPECT_EQ(reconstructCoast(z, std::nullopt, s).land.size(), 2u);
}
