#pragma once
// Internal to geo/: small helpers around GDAL handles. Not a public header.
#include <gdal.h>
#include <memory>
#include <ogr_spatialref.h>
#include <string>

namespace macchia::geo::detail {

struct DatasetCloser {
  void operator()(GDALDatasetH h) const {
    if (h) GDALClose(h);
  }
};
using DatasetPtr = std::unique_ptr<void, DatasetCloser>;

// The last GDAL error message, or a placeholder when GDAL said nothing.
std::string lastGdalError();

// Throws InputError("<what>: <GDAL's message>") unless err is CE_None.
void check(CPLErr err, const std::string& what);

// WGS 84 lon/lat with lon first, whatever the CRS's official axis order.
OGRSpatialReference wgs84LonLat();

} // namespace macchia::geo::detail
