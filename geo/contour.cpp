#include "geo/contour.hpp"

#include "geo/error.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <cmath>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

namespace macchia::geo {

double Ring::areaM2() const {
  double a = 0;
  for (std::size_t i = 0, n = points.size(); i < n; ++i) {
    const LocalXY& p = points[i];
    const LocalXY& q = points[(i + 1) % n];
    a += p.x * q.y - q.x * p.y;
  }
  return std::abs(0.5 * a);
}

double Ring::lengthM() const {
  double l = 0;
  for (std::size_t i = 0, n = points.size(); i < n; ++i) {
    const LocalXY& p = points[i];
    const LocalXY& q = points[(i + 1) % n];
    l += std::hypot(q.x - p.x, q.y - p.y);
  }
  return l;
}

bool onGridEdge(const GridSpec& g, const LocalXY& a, const LocalXY& b) {
  const double eps = 1e-6 * std::max(1.0, g.cellM);
  auto same = [eps](double u, double v) { return std::abs(u - v) < eps; };
  return (same(a.x, g.xMinM) && same(b.x, g.xMinM)) ||
         (same(a.x, g.xMaxM()) && same(b.x, g.xMaxM())) ||
         (same(a.y, g.yMinM()) && same(b.y, g.yMinM())) ||
         (same(a.y, g.yMaxM) && same(b.y, g.yMaxM));
}

namespace {
Ring toRing(const OGRLinearRing* r, const GridSpec& g) {
  Ring out;
  const int n = r->getNumPoints();
  // GDAL repeats the first point at the end; our rings close implicitly.
  for (int i = 0; i + 1 < n; ++i) {
    LocalXY p{r->getX(i), r->getY(i)};
    // Snap points on the outer edge exactly onto it (the mirror puts them
    // there up to float rounding of the field).
    const double eps = 0.05 * g.cellM; // only the padding puts points this close to the edge
    if (std::abs(p.x - g.xMinM) < eps) p.x = g.xMinM;
    if (std::abs(p.x - g.xMaxM()) < eps) p.x = g.xMaxM();
    if (std::abs(p.y - g.yMinM()) < eps) p.y = g.yMinM();
    if (std::abs(p.y - g.yMaxM) < eps) p.y = g.yMaxM;
    if (!out.points.empty() && std::abs(out.points.back().x - p.x) < 1e-9 &&
        std::abs(out.points.back().y - p.y) < 1e-9)
      continue;
    out.points.push_back(p);
  }
  return out;
}
// Marching squares stops at the outermost cell centres: a shore that meets the
// grid edge ends half a cell short of it, and a region cut by a corner cuts the
// corner diagonally. Extend both onto the edge so rings follow it exactly.
int edgeOf(const GridSpec& g, const LocalXY& p) { // bit mask: 1 W, 2 E, 4 S, 8 N
  const double eps = 1e-6 * g.cellM;
  return (std::abs(p.x - g.xMinM) < eps ? 1 : 0) | (std::abs(p.x - g.xMaxM()) < eps ? 2 : 0) |
         (std::abs(p.y - g.yMinM()) < eps ? 4 : 0) | (std::abs(p.y - g.yMaxM) < eps ? 8 : 0);
}

LocalXY projectOnto(const GridSpec& g, int edge, LocalXY p) {
  if (edge & 1) p.x = g.xMinM;
  if (edge & 2) p.x = g.xMaxM();
  if (edge & 4) p.y = g.yMinM();
  if (edge & 8) p.y = g.yMaxM;
  return p;
}

// Within half a cell of an edge (and not on it): the last centre row/column.
int nearEdge(const GridSpec& g, const LocalXY& p) {
  const double h = 0.5 * g.cellM + 1e-6 * g.cellM;
  return (p.x - g.xMinM < h ? 1 : 0) | (g.xMaxM() - p.x < h ? 2 : 0) |
         (p.y - g.yMinM() < h ? 4 : 0) | (g.yMaxM - p.y < h ? 8 : 0);
}

void closeAlongEdges(Ring& ring, const GridSpec& g) {
  std::vector<LocalXY> out;
  const std::size_t n = ring.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const LocalXY& a = ring.points[i];
    const LocalXY& b = ring.points[(i + 1) % n];
    out.push_back(a);
    const int ea = edgeOf(g, a), eb = edgeOf(g, b);
    if (ea && eb && !(ea & eb)) {
      out.push_back(projectOnto(g, ea | eb, a)); // the corner between two edges
    } else if (ea && !eb && (nearEdge(g, b) & ea)) {
      out.push_back(projectOnto(g, ea, b)); // the shore reaches the edge below b
    } else if (eb && !ea && (nearEdge(g, a) & eb)) {
      out.push_back(projectOnto(g, eb, a));
    }
  }
  ring.points = std::move(out);
}

} // namespace

std::vector<RegionPolygon> regionsAtOrAbove(const Grid<float>& field, double level) {
  initGdal();
  const GridSpec& s = field.spec();
  const int w = s.width + 2, h = s.height + 2;
  std::vector<float> padded(std::size_t(w) * h);
  const float lv = float(level);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const int sc = std::clamp(c - 1, 0, s.width - 1), sr = std::clamp(r - 1, 0, s.height - 1);
      float v = field(sc, sr);
      const bool pad = c == 0 || r == 0 || c == w - 1 || r == h - 1;
      if (pad) v = std::min(v, 2 * lv - v); // mirrored below the level: closes on the edge
      padded[std::size_t(r) * w + c] = v;
    }
  detail::DatasetPtr ds(GDALCreate(GDALGetDriverByName("MEM"), "", w, h, 1, GDT_Float32, nullptr));
  double gt[6] = {s.xMinM - s.cellM, s.cellM, 0, s.yMaxM + s.cellM, 0, -s.cellM};
  GDALSetGeoTransform(ds.get(), gt);
  GDALRasterBandH band = GDALGetRasterBand(ds.get(), 1);
  detail::check(GDALRasterIO(band, GF_Write, 0, 0, w, h, padded.data(), w, h, GDT_Float32, 0, 0),
                "contour: cannot stage the field");

  GDALDriver* memDrv = GetGDALDriverManager()->GetDriverByName("Memory");
  std::unique_ptr<GDALDataset> vds(memDrv->Create("", 0, 0, 0, GDT_Unknown, nullptr));
  OGRLayer* layer = vds->CreateLayer("regions", nullptr, wkbMultiPolygon, nullptr);
  OGRFieldDefn fmin("lo", OFTReal), fmax("hi", OFTReal);
  layer->CreateField(&fmin);
  layer->CreateField(&fmax);
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "FIXED_LEVELS", CPLSPrintf("%.9g", level));
  opts = CSLSetNameValue(opts, "POLYGONIZE", "YES");
  opts = CSLSetNameValue(opts, "ELEV_FIELD_MIN", "0");
  opts = CSLSetNameValue(opts, "ELEV_FIELD_MAX", "1");
  const CPLErr err = GDALContourGenerateEx(band, OGRLayer::ToHandle(layer), opts, nullptr, nullptr);
  CSLDestroy(opts);
  detail::check(err, "contour: GDAL's contour generation failed");

  std::vector<RegionPolygon> out;
  layer->ResetReading();
  for (auto& feature : *layer) {
    // The band below the level ends at it; ours starts there (its "lo" is not
    // reliable: GDAL clamps it).
    if (feature->GetFieldAsDouble(1) <= level + 1e-9) continue;
    const OGRGeometry* geom = feature->GetGeometryRef();
    if (!geom) continue;
    const OGRMultiPolygon* mp = geom->toMultiPolygon();
    for (const OGRPolygon* poly : *mp) {
      RegionPolygon rp;
      rp.outer = toRing(poly->getExteriorRing(), s);
      closeAlongEdges(rp.outer, s);
      for (int i = 0; i < poly->getNumInteriorRings(); ++i)
        rp.holes.push_back(toRing(poly->getInteriorRing(i), s));
      if (rp.outer.points.size() >= 3) out.push_back(std::move(rp));
    }
  }
  return out;
}

} // namespace macchia::geo
