#include "geo/local_frame.hpp"
#include "geo/raster_source.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <gtest/gtest.h>
#include <memory>
#include <ogr_spatialref.h>

using namespace macchia::geo;

namespace {
double metresBetween(LonLat a, LonLat b) {
  double s = 0;
  GeographicLib::Geodesic::WGS84().Inverse(a.lat, a.lon, b.lat, b.lon, s);
  return s;
}

// Points around Haifa out to ~60 km, on a fixed pattern.
std::vector<LonLat> pointsAround(double lat, double lon) {
  std::vector<LonLat> pts;
  for (int i = -5; i <= 5; ++i)
    for (int j = -5; j <= 5; ++j)
      pts.push_back({lon + i * 0.11 + j * 0.003, lat + j * 0.1 - i * 0.002});
  return pts;
}
} // namespace

TEST(LocalFrame, enuRoundTripIsWithinAMillimetre) {
  const LocalFrame f = LocalFrame::enu(32.81, 34.98);
  for (const LonLat p : pointsAround(32.81, 34.98)) {
    const LocalXY xy = f.toLocal(p.lat, p.lon);
    EXPECT_LT(metresBetween(p, f.toLonLat(xy.x, xy.y)), 1e-3) << p.lon << " " << p.lat;
  }
}

TEST(LocalFrame, utmRoundTripIsWithinAMillimetreAndOriginIsZero) {
  const LocalFrame f = LocalFrame::utm(32.81, 34.98);
  EXPECT_EQ(f.utmZone(), 36);
  const LocalXY o = f.toLocal(32.81, 34.98);
  EXPECT_NEAR(o.x, 0.0, 1e-6);
  EXPECT_NEAR(o.y, 0.0, 1e-6);
  for (const LonLat p : pointsAround(32.81, 34.98)) {
    const LocalXY xy = f.toLocal(p.lat, p.lon);
    EXPECT_LT(metresBetween(p, f.toLonLat(xy.x, xy.y)), 1e-3);
  }
}

TEST(LocalFrame, enuEastAndNorthPointTheRightWay) {
  const LocalFrame f = LocalFrame::enu(32.81, 34.98);
  const LocalXY east = f.toLocal(32.81, 34.99), north = f.toLocal(32.82, 34.98);
  EXPECT_GT(east.x, 900);
  EXPECT_NEAR(east.y, 0.0, 1.0);
  EXPECT_GT(north.y, 1100);
  EXPECT_NEAR(north.x, 0.0, 1e-6);
  EXPECT_NEAR(f.gridNorthToTrueDeg(0, 0), 0.0, 1e-6);
}

// The CRS we write into GeoTIFFs must place every pixel where our frame does,
// or QGIS would show the outputs shifted.
TEST(LocalFrame, writtenCrsAgreesWithTheFrameWithinAMillimetre) {
  initGdal();
  for (const LocalFrame& f : {LocalFrame::enu(32.81, 34.98), LocalFrame::utm(32.81, 34.98)}) {
    OGRSpatialReference local, ll;
    ASSERT_EQ(local.importFromWkt(f.crsWkt().c_str()), OGRERR_NONE);
    ll.SetWellKnownGeogCS("WGS84");
    ll.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    local.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&ll, &local));
    ASSERT_TRUE(ct);
    for (const LonLat p : pointsAround(32.81, 34.98)) {
      double x = p.lon, y = p.lat;
      ASSERT_TRUE(ct->Transform(1, &x, &y));
      const LocalXY ours = f.toLocal(p.lat, p.lon);
      EXPECT_NEAR(x - f.crsOffsetX(), ours.x, 1e-3) << f.crsName();
      EXPECT_NEAR(y - f.crsOffsetY(), ours.y, 1e-3) << f.crsName();
    }
  }
}

// The true azimuth of the local +y axis, against the geometry itself: step 1 m
// along +y and measure the step's direction on the ellipsoid (GeographicLib's
// geodesic inverse). East of a UTM zone's central meridian grid north lies
// clockwise of true north; west of it, anticlockwise; ENU's +y is true north at
// the origin.
TEST(LocalFrame, gridNorthToTrueMatchesTheDirectionOfAStepAlongY) {
  const GeographicLib::Geodesic& geod = GeographicLib::Geodesic::WGS84();
  for (const double lon : {35.9, 30.2, 34.99}) {
    for (const bool utm : {true, false}) {
      const LocalFrame f = utm ? LocalFrame::utm(32.8, lon) : LocalFrame::enu(32.8, lon);
      for (const double x : {0.0, -20000.0, 25000.0}) {
        const LonLat a = f.toLonLat(x, 5000.0), b = f.toLonLat(x, 5001.0);
        double s12 = 0, azi1 = 0, azi2 = 0;
        geod.Inverse(a.lat, a.lon, b.lat, b.lon, s12, azi1, azi2);
        EXPECT_NEAR(f.gridNorthToTrueDeg(x, 5000.0), azi1, 1e-3)
            << (utm ? "UTM" : "ENU") << " lon " << lon << " x " << x;
      }
    }
  }
  EXPECT_GT(LocalFrame::utm(32.8, 35.9).gridNorthToTrueDeg(0, 0), 1.0);  // east of 33°E
  EXPECT_LT(LocalFrame::utm(32.8, 30.2).gridNorthToTrueDeg(0, 0), -1.0); // west of 33°E
}
