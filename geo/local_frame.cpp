#include "geo/local_frame.hpp"

#include "geo/error.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ogr_spatialref.h>

namespace macchia::geo {

LonLatBox LonLatBox::intersect(const LonLatBox& o) const {
  return {std::max(west, o.west), std::max(south, o.south), std::min(east, o.east),
          std::min(north, o.north)};
}

struct LocalFrame::Impl {
  GeographicLib::LocalCartesian enu;
  explicit Impl(double lat, double lon)
      : enu(lat, lon, 0.0) {}
};

LocalFrame::LocalFrame(Projection p, double lat, double lon)
    : projection_(p)
    , originLat_(lat)
    , originLon_(lon)
    , impl_(std::make_shared<const Impl>(lat, lon)) {
  if (!(lat >= -90 && lat <= 90 && lon >= -180 && lon <= 180))
    throw InputError("frame: origin lat/lon out of range: " + std::to_string(lat) + ", " +
                     std::to_string(lon));
  if (p == Projection::Utm) {
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(lat, lon, zone_, north_, x, y);
    if (zone_ == GeographicLib::UTMUPS::UPS)
      throw InputError("frame: projection = \"utm\" is not defined at latitude " +
                       std::to_string(lat) + " (polar); use \"enu\"");
    offsetX_ = x;
    offsetY_ = y;
  }
}

LocalFrame LocalFrame::enu(double lat, double lon) {
  return LocalFrame(Projection::Enu, lat, lon);
}
LocalFrame LocalFrame::utm(double lat, double lon) {
  return LocalFrame(Projection::Utm, lat, lon);
}

LocalXY LocalFrame::toLocal(double lat, double lon) const {
  if (projection_ == Projection::Utm) {
    int zone = 0;
    bool north = true;
    double x = 0, y = 0;
    GeographicLib::UTMUPS::Forward(lat, lon, zone, north, x, y, zone_);
    // A southern point in a northern-origin frame: keep one continuous northing.
    if (north != north_)
      y += north_ ? -GeographicLib::UTMUPS::UTMShift() : GeographicLib::UTMUPS::UTMShift();
    return {x - offsetX_, y - offsetY_};
  }
  double x = 0, y = 0, z = 0;
  impl_->enu.Forward(lat, lon, 0.0, x, y, z);
  return {x, y};
}

LonLat LocalFrame::toLonLat(double xM, double yM) const {
  if (projection_ == Projection::Utm) {
    double lat = 0, lon = 0;
    GeographicLib::UTMUPS::Reverse(zone_, north_, xM + offsetX_, yM + offsetY_, lat, lon);
    return {lon, lat};
  }
  // The ground point whose ENU (x, y) are given lies below the tangent plane;
  // find the ENU z where the ellipsoidal height is 0. dh/dz is ~1, so a few
  // Newton-like steps converge to well under a micrometre.
  double z = -(xM * xM + yM * yM) / (2.0 * 6378137.0);
  double lat = 0, lon = 0, h = 0;
  for (int i = 0; i < 4; ++i) {
    impl_->enu.Reverse(xM, yM, z, lat, lon, h);
    if (std::abs(h) < 1e-7) break;
    z -= h;
  }
  return {lon, lat};
}

std::string LocalFrame::crsWkt() const {
  OGRSpatialReference srs;
  if (projection_ == Projection::Utm) {
    srs.SetWellKnownGeogCS("WGS84");
    srs.SetUTM(zone_, north_ ? TRUE : FALSE);
    srs.AutoIdentifyEPSG();
  } else {
    srs.SetWellKnownGeogCS("WGS84");
    srs.SetOrthographic(originLat_, originLon_, 0.0, 0.0);
    srs.SetProjCS("Macchia local ENU (orthographic)");
  }
  char* wkt = nullptr;
  const char* options[] = {"FORMAT=WKT2_2018", nullptr};
  srs.exportToWkt(&wkt, options);
  std::string out = wkt ? wkt : "";
  CPLFree(wkt);
  return out;
}

std::string LocalFrame::crsName() const {
  char buf[200];
  if (projection_ == Projection::Utm)
    std::snprintf(buf, sizeof buf, "EPSG:%d", (north_ ? 32600 : 32700) + zone_);
  else
    std::snprintf(
        buf, sizeof buf,
        "+proj=ortho +lat_0=%.9f +lon_0=%.9f +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs",
        originLat_, originLon_);
  return buf;
}

double LocalFrame::gridNorthToTrueDeg(double xM, double yM) const {
  const LonLat p = toLonLat(xM, yM);
  if (projection_ == Projection::Utm) {
    // Grid convergence: GeographicLib's gamma is the bearing of grid north
    // clockwise from true north (positive east of the central meridian up north).
    GeographicLib::TransverseMercator const& tm = GeographicLib::TransverseMercator::UTM();
    double x = 0, y = 0, gamma = 0, k = 0;
    const double lon0 = 6.0 * zone_ - 183.0;
    tm.Forward(lon0, p.lat, p.lon, x, y, gamma, k);
    return gamma;
  }
  // Azimuth of the local +y direction at (x, y): difference of two nearby points.
  const LonLat q = toLonLat(xM, yM + 1.0);
  const double dLat = (q.lat - p.lat);
  const double dLon = (q.lon - p.lon) * std::cos(p.lat * M_PI / 180.0);
  return std::atan2(dLon, dLat) * 180.0 / M_PI;
}

} // namespace macchia::geo
