#include "geo/rasterize.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <cmath>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <memory>
#include <ogr_geometry.h>

namespace macchia::geo {

namespace {

OGRPolygon toOgr(const LocalPolygon& p) {
  OGRPolygon out;
  for (const LocalRing& r : p.rings) {
    OGRLinearRing ring;
    for (const LocalXY& q : r)
      ring.addPoint(q.x, q.y);
    ring.closeRings();
    out.addRing(&ring);
  }
  return out;
}

// An in-memory raster over the grid, in the frame's metres.
std::unique_ptr<GDALDataset> memoryGrid(const GridSpec& g, GDALDataType type) {
  std::unique_ptr<GDALDataset> mem(GetGDALDriverManager()->GetDriverByName("MEM")->Create(
      "", g.width, g.height, 1, type, nullptr));
  if (!mem) throw std::runtime_error("rasterize: cannot allocate a grid");
  double gt[6] = {g.xMinM, g.cellM, 0.0, g.yMaxM, 0.0, -g.cellM};
  mem->SetGeoTransform(gt);
  return mem;
}

} // namespace

double polygonAreaM2(const LocalPolygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.rings.size(); ++i) {
    const LocalRing& r = p.rings[i];
    double s = 0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const LocalXY& u = r[k];
      const LocalXY& v = r[(k + 1) % r.size()];
      s += u.x * v.y - v.x * u.y;
    }
    a += (i == 0 ? 1 : -1) * std::abs(0.5 * s);
  }
  return std::max(0.0, a);
}

Grid<float> rasterizePolygons(const GridSpec& g, const std::vector<LocalPolygon>& polygons,
                              float fill) {
  initGdal();
  Grid<float> out(g, fill);
  if (polygons.empty() || g.cells() == 0) return out;
  const std::unique_ptr<GDALDataset> mem = memoryGrid(g, GDT_Float32);
  GDALRasterBand* band = mem->GetRasterBand(1);
  if (band->RasterIO(GF_Write, 0, 0, g.width, g.height, out.values().data(), g.width, g.height,
                     GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("rasterize: cannot stage the grid");
  std::vector<OGRPolygon> geoms;
  geoms.reserve(polygons.size());
  std::vector<OGRGeometryH> handles;
  std::vector<double> values;
  for (const LocalPolygon& p : polygons) {
    if (p.rings.empty() || p.rings[0].size() < 3) continue;
    geoms.push_back(toOgr(p));
    values.push_back(double(p.value));
  }
  for (OGRPolygon& q : geoms)
    handles.push_back(OGRGeometry::ToHandle(&q));
  int bands[] = {1};
  CPLErrorReset();
  if (GDALRasterizeGeometries(GDALDataset::ToHandle(mem.get()), 1, bands, int(handles.size()),
                              handles.data(), nullptr, nullptr, values.data(), nullptr, nullptr,
                              nullptr) != CE_None)
    throw std::runtime_error("rasterize: " + detail::lastGdalError());
  if (band->RasterIO(GF_Read, 0, 0, g.width, g.height, out.values().data(), g.width, g.height,
                     GDT_Float32, 0, 0) != CE_None)
    throw std::runtime_error("rasterize: cannot read the grid back");
  return out;
}

Grid<std::uint8_t> rasterizeLines(const GridSpec& g,
                                  const std::vector<std::vector<LocalXY>>& lines) {
  initGdal();
  Grid<std::uint8_t> out(g, 0);
  if (lines.empty() || g.cells() == 0) return out;
  const std::unique_ptr<GDALDataset> mem = memoryGrid(g, GDT_Byte);
  std::vector<OGRLineString> geoms(lines.size());
  std::vector<OGRGeometryH> handles;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (const LocalXY& q : lines[i])
      geoms[i].addPoint(q.x, q.y);
    handles.push_back(OGRGeometry::ToHandle(&geoms[i]));
  }
  std::vector<double> burn(handles.size(), 1.0);
  int bands[] = {1};
  const char* options[] = {"ALL_TOUCHED=TRUE", nullptr};
  CPLErrorReset();
  if (GDALRasterizeGeometries(GDALDataset::ToHandle(mem.get()), 1, bands, int(handles.size()),
                              handles.data(), nullptr, nullptr, burn.data(),
                              const_cast<char**>(options), nullptr, nullptr) != CE_None)
    throw std::runtime_error("rasterize: " + detail::lastGdalError());
  if (mem->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, g.width, g.height, out.values().data(),
                                      g.width, g.height, GDT_Byte, 0, 0) != CE_None)
    throw std::runtime_error("rasterize: cannot read the grid back");
  return out;
}

} // namespace macchia::geo
