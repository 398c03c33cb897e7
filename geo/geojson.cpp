#include "geo/geojson.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <filesystem>
#include <map>
#include <ogrsf_frmts.h>

namespace macchia::geo {

namespace {
OGRLineString* line(const std::vector<LocalXY>& pts, const LocalFrame& f, bool close) {
  auto* l = close ? new OGRLinearRing() : new OGRLineString();
  for (const LocalXY& p : pts) {
    const LonLat ll = f.toLonLat(p.x, p.y);
    l->addPoint(ll.lon, ll.lat);
  }
  if (close && !pts.empty()) l->addPoint(l->getX(0), l->getY(0));
  return l;
}
} // namespace

void writeGeoJson(const std::string& path, const std::vector<Feature>& features,
                  const LocalFrame& frame, const std::string& layerName) {
  initGdal();
  // GDAL writes into memory; writeWholeFile checks every write to the disk.
  const std::string mem = vsimemName(".geojson");
  struct Unlink {
    std::string p;
    ~Unlink() { VSIUnlink(p.c_str()); }
  } cleanup{mem};
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GeoJSON");
  std::unique_ptr<GDALDataset> ds(drv->Create(mem.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (!ds) throw InputError("output: cannot create " + path + " (" + detail::lastGdalError() + ")");
  OGRSpatialReference ll = detail::wgs84LonLat();
  char** lopts = nullptr;
  lopts = CSLSetNameValue(lopts, "RFC7946", "YES");
  lopts = CSLSetNameValue(lopts, "COORDINATE_PRECISION", "8");
  lopts = CSLSetNameValue(lopts, "WRITE_NAME", "YES");
  OGRLayer* layer = ds->CreateLayer(layerName.c_str(), &ll, wkbUnknown, lopts);
  CSLDestroy(lopts);
  if (!layer) throw InputError("output: cannot create a layer in " + path);

  std::map<std::string, int> fieldIndex;
  for (const Feature& f : features)
    for (const auto& [name, value] : f.properties) {
      if (fieldIndex.count(name)) continue;
      const OGRFieldType t = std::holds_alternative<std::int64_t>(value) ? OFTInteger64
                             : std::holds_alternative<double>(value)     ? OFTReal
                                                                         : OFTString;
      OGRFieldDefn def(name.c_str(), t);
      layer->CreateField(&def);
      fieldIndex[name] = int(fieldIndex.size());
    }

  for (const Feature& f : features) {
    OGRFeature feat(layer->GetLayerDefn());
    for (const auto& [name, value] : f.properties) {
      const int i = fieldIndex.at(name);
      if (auto v = std::get_if<std::int64_t>(&value))
        feat.SetField(i, GIntBig(*v));
      else if (auto d = std::get_if<double>(&value))
        feat.SetField(i, *d);
      else
        feat.SetField(i, std::get<std::string>(value).c_str());
    }
    switch (f.kind) {
    case Feature::Kind::Point: {
      const LonLat p = frame.toLonLat(f.parts.at(0).at(0).x, f.parts[0][0].y);
      OGRPoint pt(p.lon, p.lat);
      feat.SetGeometry(&pt);
      break;
    }
    case Feature::Kind::LineString:
      feat.SetGeometryDirectly(line(f.parts.at(0), frame, false));
      break;
    case Feature::Kind::MultiLineString: {
      auto* m = new OGRMultiLineString();
      for (const auto& part : f.parts)
        m->addGeometryDirectly(line(part, frame, false));
      feat.SetGeometryDirectly(m);
      break;
    }
    case Feature::Kind::Polygon: {
      auto* poly = new OGRPolygon();
      for (const auto& ring : f.parts)
        poly->addRingDirectly(static_cast<OGRLinearRing*>(line(ring, frame, true)));
      feat.SetGeometryDirectly(poly);
      break;
    }
    }
    if (layer->CreateFeature(&feat) != OGRERR_NONE)
      throw OutputError("output: cannot write a feature to " + path + " (" +
                        detail::lastGdalError() + ")");
  }
  CPLErrorReset();
  ds.reset();
  if (CPLGetLastErrorType() >= CE_Failure)
    throw OutputError("output: cannot finish " + path + " (" + detail::lastGdalError() + ")");
  writeGdalMemFile(mem, path);
}

} // namespace macchia::geo
