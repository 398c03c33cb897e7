// The coast follows the image where the image sees it (stages/coast_fusion.hpp).
#include "pipeline/shoreline_check.hpp"
#include "scene/scene.hpp"
#include "stages/classification.hpp"
#include "stages/coast_fusion.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>

using namespace macchia;

namespace {

ShorelineDistance distanceWith(bool fuse) {
  Scene s = loadScene(test::sampleScene());
  s.dem.fuseImage = fuse;
  Georeferenced geo = Georeferencer(s.georeference).run();
  const std::optional<Classification> c = classifyImage(s.classify, geo);
  resolveDem(s.dem, geo, c);
  const classify::Coast coast = reconstructCoastline(s.sea, geo, c);
  return shorelineDistance(readReferenceShoreline(s.referenceShoreline->string(), geo.frame), coast,
                           geo.elevationM.spec());
}

} // namespace

// 27 km of shoreline digitised by eye on the image (labels/PROTOCOL.md), the
// port's quays and breakwaters included, none of which the DEM has.
TEST(CoastFusion, theSampleCoastIsCloserToTheDigitisedShorelineThanTheDemAlone) {
  const ShorelineDistance dem = distanceWith(false), fused = distanceWith(true);
  EXPECT_GT(dem.referenceLengthM, 25000.0);
  EXPECT_GT(dem.meanM, 100.0) << "the DEM alone (measured 142 m)";
  EXPECT_LT(fused.meanM, 0.5 * dem.meanM) << "fused " << fused.meanM << ", DEM " << dem.meanM;
  EXPECT_LT(fused.meanM, 30.0);   // within one DEM cell (measured 25.9 m; the DEM alone 142 m)
  EXPECT_LT(fused.medianM, 22.0); // measured 18.6 m
}

// A flat 2 m DEM whose left third the image sees as sea joined to the DEM's
// sea (one column at 0 m), and whose right half of the sea the image sees a
// pier in: the sea moves to the image's edge, the pier rises out of it.
TEST(CoastFusion, imageSeaIsLoweredAndImageLandRaisedAtTheImageEdge) {
  const geo::GridSpec spec{30, 20, 0, 600, 30};
  Georeferenced geo;
  geo.elevationM = geo::Grid<float>(spec, 2.0f);
  for (int r = 0; r < 20; ++r)
    geo.elevationM(0, r) = 0.0f;
  geo.image =
      geo::RgbImage{geo::Grid<geo::Rgb8>(spec), geo::Grid<std::uint8_t>(spec, 1), spec.cells(), {}};
  Classification c;
  c.classes.classes = {{"sea", classify::Cover::Water, {}, {}, false},
                       {"land", classify::Cover::Bare, {}, {}, false}};
  c.classMap = geo::Grid<std::uint8_t>(spec, 1);
  for (int r = 0; r < 20; ++r)
    for (int col = 0; col < 10; ++col)
      c.classMap(col, r) = (col >= 3 && r >= 5 && r < 8) ? 1 : 0; // a 3-cell-wide pier
  DemOptions o;
  const CoastFusion f = fuseImageCoast(o, geo, c);
  EXPECT_EQ(f.lowered, std::size_t(9 * 20 - 7 * 3)); // columns 1..9 but the pier
  for (int r = 0; r < 20; ++r)
    for (int col = 0; col < 30; ++col) {
      const bool sea = col < 10 && !(col >= 3 && r >= 5 && r < 8);
      if (sea)
        EXPECT_LT(geo.elevationM(col, r), o.seaLevelM) << col << "," << r;
      else
        EXPECT_GT(geo.elevationM(col, r), o.seaLevelM) << col << "," << r;
    }
  // The contour at sea level runs between the edge cells' centres: the
  // pixel edge, x = 300 m.
  const float a = geo.elevationM(9, 15), b = geo.elevationM(10, 15);
  const double t = (o.seaLevelM - a) / (b - a);
  EXPECT_NEAR(spec.centreX(9) + t * spec.cellM, 300.0, 1.0);

  // With fuse_image = false nothing moves.
  Georeferenced again = geo;
  again.elevationM = geo::Grid<float>(spec, 2.0f);
  o.fuseImage = false;
  EXPECT_EQ(fuseImageCoast(o, again, c).lowered, 0u);
}

// A bright wave or a ship far out at sea is no islet to raise.
TEST(CoastFusion, aSmallImageIsletOffTheCoastStaysSea) {
  const geo::GridSpec spec{40, 40, 0, 1200, 30};
  Georeferenced geo;
  geo.elevationM = geo::Grid<float>(spec, 0.0f);
  for (int r = 0; r < 40; ++r)
    for (int col = 30; col < 40; ++col)
      geo.elevationM(col, r) = 10.0f;
  geo.image =
      geo::RgbImage{geo::Grid<geo::Rgb8>(spec), geo::Grid<std::uint8_t>(spec, 1), spec.cells(), {}};
  Classification c;
  c.classes.classes = {{"sea", classify::Cover::Water, {}, {}, false},
                       {"land", classify::Cover::Bare, {}, {}, false}};
  c.classMap = geo::Grid<std::uint8_t>(spec, 0);
  for (int r = 0; r < 40; ++r)
    for (int col = 30; col < 40; ++col)
      c.classMap(col, r) = 1;
  c.classMap(10, 10) = c.classMap(11, 10) = 1; // 1800 m², under min_area_m2
  const CoastFusion f = fuseImageCoast(DemOptions{}, geo, c);
  EXPECT_EQ(f.raised, 0u);
  EXPECT_LT(geo.elevationM(10, 10), 0.5f);
}
