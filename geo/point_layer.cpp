#include "geo/point_layer.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"
#include "geo/gpkg_rtree.hpp"
#include "geo/raster_source.hpp"

#include <cerrno>
#include <cpl_conv.h>
#include <cstring>
#include <memory>
#include <ogrsf_frmts.h>
#include <tbb/parallel_for.h>

namespace macchia::geo {

namespace {
std::unique_ptr<OGRFieldDomain> codedDomain(const CodedDomain& d) {
  std::vector<OGRCodedValue> coded;
  for (std::size_t i = 0; i < d.values.size(); ++i)
    coded.push_back({CPLStrdup(std::to_string(i).c_str()), CPLStrdup(d.values[i].c_str())});
  return std::make_unique<OGRCodedFieldDomain>(d.name, d.description, OFTInteger, OFSTNone,
                                               std::move(coded));
}

// Pins the date GDAL stamps (gpkg_contents.last_change) for this thread.
struct PinnedDate {
  PinnedDate() { CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", "2000-01-01T00:00:00.000Z"); }
  ~PinnedDate() { CPLSetThreadLocalConfigOption("OGR_CURRENT_DATE", nullptr); }
};
} // namespace

void writePointGeoPackage(const std::string& path, PointLayer in, const LocalFrame& frame) {
  initGdal();
  const PinnedDate pinned;
  auto fail = [&](const std::string& what) {
    // SQLite's "disk I/O error" hides the OS's reason: name a full disk or a
    // file too large when that is what the last failed write met.
    const int e = errno;
    std::string why = detail::lastGdalError();
    if (e == EFBIG || e == ENOSPC || e == EDQUOT) why += std::string(" (") + std::strerror(e) + ")";
    throw OutputError("output: cannot write " + path + " (" + what + ": " + why + ")");
  };
  for (const PointColumn& c : in.columns)
    if (c.values.size() != in.points.size())
      throw std::invalid_argument("writePointGeoPackage: column " + c.name + " has " +
                                  std::to_string(c.values.size()) + " values for " +
                                  std::to_string(in.points.size()) + " points");
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (!drv) fail("GDAL has no GeoPackage driver");
  std::unique_ptr<GDALDataset> ds(drv->Create(path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) fail("cannot create the GeoPackage");
  std::string why;
  for (const CodedDomain& d : in.domains)
    if (!ds->AddFieldDomain(codedDomain(d), why)) fail("cannot add domain " + d.name + ": " + why);

  OGRSpatialReference ll = detail::wgs84LonLat();
  // The index is bulk-loaded after GDAL has closed the file (gpkg_rtree.hpp).
  char** lopts = CSLSetNameValue(nullptr, "SPATIAL_INDEX", "NO");
  if (!in.description.empty())
    lopts = CSLSetNameValue(lopts, "DESCRIPTION", in.description.c_str());
  OGRLayer* layer = ds->CreateLayer(in.name.c_str(), &ll, wkbPoint, lopts);
  CSLDestroy(lopts);
  if (!layer) fail("cannot create layer " + in.name);
  for (const PointColumn& c : in.columns) {
    OGRFieldDefn def(c.name.c_str(), c.integer ? OFTInteger : OFTReal);
    def.SetSubType(c.integer ? OFSTInt16 : OFSTFloat32);
    if (!c.domain.empty()) def.SetDomainName(c.domain.c_str());
    if (layer->CreateField(&def) != OGRERR_NONE) fail("cannot add field " + c.name);
  }

  // Geodesy in parallel; GDAL writes on one thread.
  std::vector<LonLat> lonLat(in.points.size());
  tbb::parallel_for(std::size_t(0), in.points.size(), [&](std::size_t i) {
    lonLat[i] = frame.toLonLat(in.points[i].x, in.points[i].y);
  });
  in.points = {};
  if (ds->StartTransaction() != OGRERR_NONE) fail("cannot start a transaction");
  OGRFeature feat(layer->GetLayerDefn());
  OGRPoint pt;
  for (std::size_t i = 0; i < lonLat.size(); ++i) {
    feat.SetFID(OGRNullFID);
    for (std::size_t c = 0; c < in.columns.size(); ++c) {
      const float v = in.columns[c].values[i];
      if (in.columns[c].integer)
        feat.SetField(int(c), int(v));
      else
        feat.SetField(int(c), double(v));
    }
    pt.setX(lonLat[i].lon);
    pt.setY(lonLat[i].lat);
    feat.SetGeometry(&pt);
    if (layer->CreateFeature(&feat) != OGRERR_NONE) fail("cannot add point " + std::to_string(i));
  }
  if (ds->CommitTransaction() != OGRERR_NONE) fail("cannot commit the points");
  in.columns = {};
  const RtreeTarget index{in.name, layer->GetGeometryColumn(), layer->GetFIDColumn()};
  CPLErrorReset();
  ds.reset();
  if (CPLGetLastErrorType() >= CE_Failure) fail("cannot finish the GeoPackage");
  addPointRtree(path, index, lonLat);
}

} // namespace macchia::geo
