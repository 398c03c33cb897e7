#pragma once
#include <memory>
#include <string>

namespace macchia::geo {

struct LonLat {
  double lon = 0.0;
  double lat = 0.0;
};

struct LonLatBox {
  double west = 0.0, south = 0.0, east = 0.0, north = 0.0;
  bool valid() const { return east > west && north > south; }
  LonLatBox intersect(const LonLatBox& o) const;
  LonLat centre() const { return {0.5 * (west + east), 0.5 * (south + north)}; }
};

struct LocalXY {
  double x = 0.0; // metres east (grid east for UTM)
  double y = 0.0; // metres north
};

enum class Projection {
  Enu, // GeographicLib LocalCartesian tangent plane at the origin
  Utm  // GeographicLib UTMUPS, zone of the origin, shifted so the origin is (0, 0)
};

// The one local metric frame every stage places things in. Local (x, y) are
// metres on the ground (height 0 above the ellipsoid); heights stay heights
// above sea level, so terrain z is never bent by earth curvature.
//
// ENU: x, y are the east/north components of GeographicLib::LocalCartesian at
// the origin, which is exactly EPSG's ellipsoidal Orthographic projection
// (method 9840) — that is the CRS written into our GeoTIFFs.
// UTM: x, y are easting/northing minus the origin's easting/northing.
class LocalFrame {
public:
  static LocalFrame enu(double originLat, double originLon);
  static LocalFrame utm(double originLat, double originLon);

  LocalXY toLocal(double lat, double lon) const;
  LonLat toLonLat(double xM, double yM) const;

  double originLat() const { return originLat_; }
  double originLon() const { return originLon_; }
  Projection projection() const { return projection_; }
  int utmZone() const { return zone_; }
  bool utmNorth() const { return north_; }
  // Local coordinates + offset = coordinates of the CRS below.
  double crsOffsetX() const { return offsetX_; }
  double crsOffsetY() const { return offsetY_; }
  // The CRS of our output rasters as WKT (orthographic or UTM on WGS 84).
  std::string crsWkt() const;
  // The CRS as a short machine-usable string for report.json: "EPSG:32636"
  // for UTM, a PROJ string for the ENU frame.
  std::string crsName() const;
  // Heading conversion: the true-north azimuth (degrees clockwise) of the local
  // +y axis at a point. Zero at the origin for ENU; the grid convergence for UTM.
  double gridNorthToTrueDeg(double xM, double yM) const;

private:
  struct Impl;
  LocalFrame(Projection p, double lat, double lon);
  Projection projection_ = Projection::Enu;
  double originLat_ = 0.0, originLon_ = 0.0;
  int zone_ = 0;
  bool north_ = true;
  double offsetX_ = 0.0, offsetY_ = 0.0;
  std::shared_ptr<const Impl> impl_;
};

} // namespace macchia::geo
