#include "geo/globe.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace macchia::geo {

std::string Geoid::findGrid() {
  std::vector<std::string> dirs;
  for (const char* var : {"PROJ_DATA", "PROJ_LIB"})
    if (const char* v = std::getenv(var); v && *v) dirs.emplace_back(v);
  dirs.emplace_back("/usr/share/proj");
  for (const auto& d : dirs)
    for (const char* name : {"egm96_15.gtx", "us_nga_egm96_15.tif"}) {
      const std::filesystem::path p = std::filesystem::path(d) / name;
      std::error_code ec;
      if (std::filesystem::is_regular_file(p, ec)) return p.string();
    }
  throw InputError("the EGM96 geoid grid (egm96_15.gtx, Debian's proj-data) was not found in "
                   "$PROJ_DATA, $PROJ_LIB or /usr/share/proj: install proj-data");
}

Geoid::Geoid(const LonLatBox& box, const std::string& gridPath)
    : path_(gridPath.empty() ? findGrid() : gridPath) {
  requireRegularFile(path_, "geoid grid");
  detail::DatasetPtr ds(GDALOpen(path_.c_str(), GA_ReadOnly));
  if (!ds) throw InputError(path_ + ": not a raster GDAL reads: " + detail::lastGdalError());
  double gt[6];
  if (GDALGetRasterCount(ds.get()) < 1 || GDALGetGeoTransform(ds.get(), gt) != CE_None ||
      !(gt[1] > 0 && gt[5] < 0) || gt[2] != 0 || gt[4] != 0)
    throw InputError(path_ + ": expected a north-up geographic grid of geoid heights");
  gridCols_ = GDALGetRasterXSize(ds.get());
  const int gridRows = GDALGetRasterYSize(ds.get());
  step_ = gt[1];
  lon0_ = gt[0] + 0.5 * gt[1];
  lat0_ = gt[3] + 0.5 * gt[5];
  wraps_ = std::abs(gridCols_ * step_ - 360.0) < 1e-6;
  // The window: whole rows (latitudes) around the box, every column (cheap: 1440).
  const double margin = 2 * step_;
  row0_ = std::clamp(int(std::floor((lat0_ - (box.north + margin)) / step_)), 0, gridRows - 1);
  const int row1 =
      std::clamp(int(std::ceil((lat0_ - (box.south - margin)) / step_)), 0, gridRows - 1);
  rows_ = row1 - row0_ + 1;
  cols_ = gridCols_;
  h_.resize(std::size_t(cols_) * std::size_t(rows_));
  detail::check(GDALRasterIO(GDALGetRasterBand(ds.get(), 1), GF_Read, 0, row0_, cols_, rows_,
                             h_.data(), cols_, rows_, GDT_Float32, 0, 0),
                path_ + ": reading the geoid heights");
}

double Geoid::at(int col, int row) const {
  if (wraps_) col = ((col % gridCols_) + gridCols_) % gridCols_;
  col = std::clamp(col, 0, cols_ - 1);
  row = std::clamp(row - row0_, 0, rows_ - 1);
  return h_[std::size_t(row) * std::size_t(cols_) + std::size_t(col)];
}

double Geoid::heightM(double lat, double lon) const {
  double fx = (lon - lon0_) / step_;
  if (wraps_) fx = std::fmod(std::fmod(fx, double(gridCols_)) + gridCols_, double(gridCols_));
  const double fy = (lat0_ - lat) / step_;
  const int c = int(std::floor(fx)), r = int(std::floor(fy));
  const double u = fx - c, v = fy - r;
  return (1 - v) * ((1 - u) * at(c, r) + u * at(c + 1, r)) +
         v * ((1 - u) * at(c, r + 1) + u * at(c + 1, r + 1));
}

double GlobePlacement::geoidM(double xM, double yM) const {
  const LonLat ll = frame_.toLonLat(xM, yM);
  return geoid_.heightM(ll.lat, ll.lon);
}

Ecef GlobePlacement::toEcef(double xM, double yM, double zM) const {
  const LonLat ll = frame_.toLonLat(xM, yM);
  Ecef p;
  GeographicLib::Geocentric::WGS84().Forward(ll.lat, ll.lon, zM + geoid_.heightM(ll.lat, ll.lon),
                                             p[0], p[1], p[2]);
  return p;
}

GlobePlacement::Enu GlobePlacement::enuAt(double xM, double yM) const {
  const LonLat ll = frame_.toLonLat(xM, yM);
  double x, y, z;
  std::vector<double> m(9); // ENU -> ECEF, row-major
  GeographicLib::Geocentric::WGS84().Forward(ll.lat, ll.lon, 0.0, x, y, z, m);
  return {{m[0], m[3], m[6]}, {m[1], m[4], m[7]}, {m[2], m[5], m[8]}};
}

std::array<double, 3> ecefToGeodetic(const Ecef& p) {
  double lat, lon, h;
  GeographicLib::Geocentric::WGS84().Reverse(p[0], p[1], p[2], lat, lon, h);
  return {lat, lon, h};
}

} // namespace macchia::geo
