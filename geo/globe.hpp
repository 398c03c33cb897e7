#pragma once
// The local frame on the globe: where a point of the flat frame (x, y on the
// ground, z above sea level) really is, in Earth-centred, Earth-fixed metres
// (WGS 84, EPSG:4978). Heights above sea level become ellipsoidal through the
// EGM96 geoid (the 15' grid Debian's proj-data ships, bilinear as PROJ reads
// it); GeographicLib's Geocentric does the rest. For exports to globes (3D
// Tiles): the frame is flat, the Earth is not, and the geoid here is ~20 m.
#include "geo/local_frame.hpp"

#include <array>
#include <string>
#include <vector>

namespace macchia::geo {

using Ecef = std::array<double, 3>;

// EGM96 geoid heights (metres above the WGS 84 ellipsoid) over a lon/lat box.
class Geoid {
public:
  // Reads the grid's window around `box` (with a margin) from `gridPath`, or
  // from the first of $PROJ_DATA, $PROJ_LIB, /usr/share/proj holding
  // egm96_15.gtx or us_nga_egm96_15.tif. Throws InputError naming the file.
  explicit Geoid(const LonLatBox& box, const std::string& gridPath = {});
  double heightM(double lat, double lon) const;
  const std::string& path() const { return path_; }
  static std::string findGrid();

private:
  std::string path_;
  int col0_ = 0, row0_ = 0, cols_ = 0, rows_ = 0, gridCols_ = 0;
  double lon0_ = 0, lat0_ = 0, step_ = 0.25; // the grid's first pixel centre, degrees
  bool wraps_ = false;                       // covers all longitudes
  std::vector<float> h_;
  double at(int col, int row) const;
};

class GlobePlacement {
public:
  GlobePlacement(const LocalFrame& frame, const Geoid& geoid)
      : frame_(frame)
      , geoid_(geoid) {}
  // A local point (z above sea level) in ECEF.
  Ecef toEcef(double xM, double yM, double zM) const;
  // East, north and up at a local point, as ECEF unit vectors (columns of
  // the ENU -> ECEF rotation).
  struct Enu {
    Ecef east, north, up;
  };
  Enu enuAt(double xM, double yM) const;
  double geoidM(double xM, double yM) const;
  const LocalFrame& frame() const { return frame_; }

private:
  const LocalFrame& frame_;
  const Geoid& geoid_;
};

// ECEF to geodetic latitude, longitude (degrees) and ellipsoidal height.
std::array<double, 3> ecefToGeodetic(const Ecef& p);

} // namespace macchia::geo
