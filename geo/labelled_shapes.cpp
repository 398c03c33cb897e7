#include "geo/labelled_shapes.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <algorithm>
#include <cmath>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <memory>
#include <ogrsf_frmts.h>

namespace macchia::geo {

namespace {

// The vector drivers a training file may reach: what QGIS saves by default.
const char* const kLabelDrivers[] = {"GeoJSON", "GPKG", nullptr};

struct TransformDeleter {
  void operator()(OGRCoordinateTransformation* t) const {
    OGRCoordinateTransformation::DestroyCT(t);
  }
};

LonLatRing toRing(const OGRLinearRing& r, const std::string& where) {
  LonLatRing out;
  out.reserve(std::size_t(r.getNumPoints()));
  for (int i = 0; i < r.getNumPoints(); ++i) {
    const LonLat p{r.getX(i), r.getY(i)};
    if (!(std::abs(p.lon) <= 180 && std::abs(p.lat) <= 90))
      throw InputError(where + ": a vertex is outside lon -180..180 / lat -90..90");
    out.push_back(p);
  }
  if (out.size() < 4) throw InputError(where + ": a polygon ring has fewer than 4 vertices");
  return out;
}

std::vector<LonLatRing> toPolygon(const OGRPolygon& p, const std::string& where) {
  std::vector<LonLatRing> rings;
  if (!p.getExteriorRing()) throw InputError(where + ": a polygon has no outer ring");
  rings.push_back(toRing(*p.getExteriorRing(), where));
  for (int i = 0; i < p.getNumInteriorRings(); ++i)
    rings.push_back(toRing(*p.getInteriorRing(i), where));
  return rings;
}

} // namespace

std::vector<LabelledShape> readLabelledShapes(const std::string& path, const std::string& property,
                                              std::size_t maxFeatures) {
  initGdal();
  requireRegularFile(path, "training");
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, kLabelDrivers));
  if (!ds)
    throw InputError("training: GDAL cannot read " + path + " as GeoJSON or GeoPackage (" +
                     detail::lastGdalError() + ")");
  const OGRSpatialReference ll = detail::wgs84LonLat();
  std::vector<LabelledShape> out;
  for (OGRLayer* layer : ds->GetLayers()) {
    const int field = layer->GetLayerDefn()->GetFieldIndex(property.c_str());
    if (field < 0)
      throw InputError("training: " + path + " layer " + layer->GetName() +
                       ": expected a property '" + property + "' naming each feature's class");
    std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> toLonLat;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef()) {
      OGRSpatialReference s(*srs);
      s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      if (!s.IsSame(&ll)) {
        toLonLat.reset(OGRCreateCoordinateTransformation(&s, &ll));
        if (!toLonLat)
          throw InputError("training: " + path + ": cannot transform its CRS to WGS 84 (" +
                           detail::lastGdalError() + ")");
      }
    }
    std::size_t n = 0;
    for (auto& f : *layer) {
      ++n;
      const std::string where = "training: " + path + " feature " + std::to_string(n);
      if (out.size() >= maxFeatures)
        throw InputError("training: " + path + ": more than " + std::to_string(maxFeatures) +
                         " features");
      LabelledShape s;
      s.feature = n;
      if (!f->IsFieldSetAndNotNull(field))
        throw InputError(where + ": no '" + property + "' (the class name)");
      s.label = f->GetFieldAsString(field);
      if (s.label.empty()) throw InputError(where + ": an empty '" + property + "'");
      OGRGeometry* g = f->GetGeometryRef();
      if (!g) throw InputError(where + ": no geometry");
      if (toLonLat && g->transform(toLonLat.get()) != OGRERR_NONE)
        throw InputError(where + ": its coordinates do not transform to WGS 84");
      switch (wkbFlatten(g->getGeometryType())) {
      case wkbPoint: {
        const OGRPoint* p = g->toPoint();
        s.points.push_back({p->getX(), p->getY()});
        break;
      }
      case wkbMultiPoint:
        for (const OGRPoint* p : *g->toMultiPoint())
          s.points.push_back({p->getX(), p->getY()});
        break;
      case wkbPolygon:
        s.polygons.push_back(toPolygon(*g->toPolygon(), where));
        break;
      case wkbMultiPolygon:
        for (const OGRPolygon* p : *g->toMultiPolygon())
          s.polygons.push_back(toPolygon(*p, where));
        break;
      default:
        throw InputError(where + ": expected a Point or Polygon, got " +
                         OGRGeometryTypeToName(g->getGeometryType()));
      }
      for (const LonLat& p : s.points)
        if (!(std::abs(p.lon) <= 180 && std::abs(p.lat) <= 90))
          throw InputError(where + ": the point is outside lon -180..180 / lat -90..90");
      out.push_back(std::move(s));
    }
  }
  return out;
}

std::vector<std::vector<LonLat>> readLines(const std::string& path, const std::string& what) {
  initGdal();
  requireRegularFile(path, what.c_str());
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, kLabelDrivers));
  if (!ds)
    throw InputError(what + ": GDAL cannot read " + path + " as GeoJSON or GeoPackage (" +
                     detail::lastGdalError() + ")");
  const OGRSpatialReference ll = detail::wgs84LonLat();
  std::vector<std::vector<LonLat>> out;
  for (OGRLayer* layer : ds->GetLayers()) {
    std::unique_ptr<OGRCoordinateTransformation, TransformDeleter> toLonLat;
    if (const OGRSpatialReference* srs = layer->GetSpatialRef()) {
      OGRSpatialReference s(*srs);
      s.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
      if (!s.IsSame(&ll)) toLonLat.reset(OGRCreateCoordinateTransformation(&s, &ll));
      if (!s.IsSame(&ll) && !toLonLat)
        throw InputError(what + ": " + path + ": cannot transform its CRS to WGS 84");
    }
    for (auto& f : *layer) {
      OGRGeometry* g = f->GetGeometryRef();
      if (!g) continue;
      if (toLonLat && g->transform(toLonLat.get()) != OGRERR_NONE)
        throw InputError(what + ": " + path + ": coordinates that do not transform to WGS 84");
      auto add = [&](const OGRLineString& l) {
        std::vector<LonLat> line;
        for (int i = 0; i < l.getNumPoints(); ++i)
          line.push_back({l.getX(i), l.getY(i)});
        if (line.size() >= 2) out.push_back(std::move(line));
      };
      const auto type = wkbFlatten(g->getGeometryType());
      if (type == wkbLineString) add(*g->toLineString());
      if (type == wkbMultiLineString)
        for (const OGRLineString* l : *g->toMultiLineString())
          add(*l);
    }
  }
  if (out.empty()) throw InputError(what + ": " + path + " holds no line");
  return out;
}

std::vector<std::size_t> cellsInPolygon(const GridSpec& grid,
                                        const std::vector<std::vector<LocalXY>>& rings) {
  if (rings.empty() || rings[0].empty()) return {};
  double x0 = rings[0][0].x, x1 = x0, y0 = rings[0][0].y, y1 = y0;
  for (const LocalXY& p : rings[0])
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  // Only the polygon's window of the grid is rasterised.
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)))
    return {};
  // Clamped as doubles: a polygon far off the grid is past what an int holds.
  auto cell = [](double v, int n) { return int(std::clamp(v, 0.0, double(n))); };
  const int c0 = cell(std::floor((x0 - grid.xMinM) / grid.cellM), grid.width);
  const int c1 = cell(std::ceil((x1 - grid.xMinM) / grid.cellM), grid.width);
  const int r0 = cell(std::floor((grid.yMaxM - y1) / grid.cellM), grid.height);
  const int r1 = cell(std::ceil((grid.yMaxM - y0) / grid.cellM), grid.height);
  if (c1 <= c0 || r1 <= r0) return {};
  const int w = c1 - c0, h = r1 - r0;
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  std::unique_ptr<GDALDataset> ds(mem->Create("", w, h, 1, GDT_Byte, nullptr));
  if (!ds)
    throw InputError("training: cannot rasterise a polygon of " + std::to_string(w) + " x " +
                     std::to_string(h) + " cells");
  double gt[6] = {grid.xMinM + c0 * grid.cellM, grid.cellM, 0,
                  grid.yMaxM - r0 * grid.cellM, 0,          -grid.cellM};
  ds->SetGeoTransform(gt);
  OGRPolygon poly;
  for (const auto& ring : rings) {
    OGRLinearRing r;
    for (const LocalXY& p : ring)
      r.addPoint(p.x, p.y);
    r.closeRings();
    poly.addRing(&r);
  }
  int band = 1;
  double burn = 1.0;
  OGRGeometryH geom = OGRGeometry::ToHandle(&poly);
  detail::check(GDALRasterizeGeometries(GDALDataset::ToHandle(ds.get()), 1, &band, 1, &geom,
                                        nullptr, nullptr, &burn, nullptr, nullptr, nullptr),
                "training: rasterise a polygon");
  std::vector<std::uint8_t> v(std::size_t(w) * std::size_t(h));
  detail::check(
      ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Byte, 0, 0, nullptr),
      "training: read a rasterised polygon");
  std::vector<std::size_t> cells;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c)
      if (v[std::size_t(r) * w + c])
        cells.push_back(std::size_t(r + r0) * grid.width + std::size_t(c + c0));
  return cells;
}

} // namespace macchia::geo
