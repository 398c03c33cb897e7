#include "geo/osm_extract.hpp"

#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/gdal_util.hpp"
#include "geo/raster_source.hpp"

#include <cmath>
#include <cpl_conv.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <memory>
#include <mutex>
#include <ogrsf_frmts.h>

namespace macchia::geo {

namespace {

// The driver reads its configuration through GDAL's file layer: an in-memory
// copy of ours, written once.
const std::string& configPath() {
  static const std::string path = [] {
    const std::string p = "/vsimem/macchia/osmconf.ini";
    const std::string_view t = osmconfText();
    VSILFILE* f = VSIFOpenL(p.c_str(), "wb");
    if (!f || VSIFWriteL(t.data(), 1, t.size(), f) != t.size() || VSIFCloseL(f) != 0)
      throw std::runtime_error("cannot stage osmconf.ini in /vsimem");
    return p;
  }();
  return path;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

struct Reader {
  const std::string& where;
  std::size_t maxVertices, vertices = 0;

  LonLat point(double x, double y) {
    if (!(std::abs(x) <= 180 && std::abs(y) <= 90))
      throw InputError(where + ": a vertex is outside lon -180..180 / lat -90..90");
    if (++vertices > maxVertices)
      throw InputError(where + ": more than " + std::to_string(maxVertices) +
                       " vertices; cut the extract to the place (osmium extract)");
    return {x, y};
  }
  LonLatRing ring(const OGRLinearRing& r) {
    LonLatRing out;
    out.reserve(std::size_t(r.getNumPoints()));
    for (int i = 0; i < r.getNumPoints(); ++i)
      out.push_back(point(r.getX(i), r.getY(i)));
    return out;
  }
  void polygon(const OGRPolygon& p, std::vector<std::vector<LonLatRing>>& out) {
    if (!p.getExteriorRing() || p.getExteriorRing()->getNumPoints() < 4) return;
    std::vector<LonLatRing> rings{ring(*p.getExteriorRing())};
    for (int i = 0; i < p.getNumInteriorRings(); ++i)
      if (p.getInteriorRing(i)->getNumPoints() >= 4) rings.push_back(ring(*p.getInteriorRing(i)));
    out.push_back(std::move(rings));
  }
};

OsmTags tagsOf(const OGRFeature& f) {
  OsmTags t;
  const OGRFeatureDefn* d = f.GetDefnRef();
  for (int i = 0; i < d->GetFieldCount(); ++i) {
    const char* name = d->GetFieldDefn(i)->GetNameRef();
    if (!f.IsFieldSetAndNotNull(i) || std::string_view(name) == "osm_id" ||
        std::string_view(name) == "osm_way_id" || std::string_view(name) == "name")
      continue;
    t.kv.emplace_back(name, f.GetFieldAsString(i));
  }
  return t;
}

std::int64_t idOf(const OGRFeature& f, const char* field) {
  const int i = f.GetFieldIndex(field);
  if (i < 0 || !f.IsFieldSetAndNotNull(i)) return 0;
  return std::strtoll(f.GetFieldAsString(i), nullptr, 10);
}

} // namespace

OsmExtract readOsmExtract(const std::string& path, const std::string& what, std::size_t maxFeatures,
                          std::size_t maxVertices) {
  initGdal();
  requireRegularFile(path, what.c_str());
  const std::string where = what + ": " + path;
  if (!(endsWith(path, ".osm.pbf") || endsWith(path, ".pbf") || endsWith(path, ".osm") ||
        endsWith(path, ".osm.gz")))
    throw InputError(where + ": expected an OpenStreetMap extract (.osm.pbf, .osm or .osm.gz)");
  const std::string open = endsWith(path, ".gz") ? "/vsigzip/" + path : path;
  const std::string config = "CONFIG_FILE=" + configPath();
  const char* drivers[] = {"OSM", nullptr};
  const char* options[] = {config.c_str(), "USE_CUSTOM_INDEXING=YES", nullptr};
  CPLErrorReset();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(open.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY,
                                                    drivers, options, nullptr));
  if (!ds)
    throw InputError(where + ": GDAL's OSM driver cannot read it (" + detail::lastGdalError() +
                     ")");
  OsmExtract out;
  Reader rd{where, maxVertices};
  bool any = false;
  LonLatBox data{180, 90, -180, -90};
  auto extend = [&](const OGRGeometry& g) {
    OGREnvelope e;
    g.getEnvelope(&e);
    data = {std::min(data.west, e.MinX), std::min(data.south, e.MinY), std::max(data.east, e.MaxX),
            std::max(data.north, e.MaxY)};
    any = true;
  };
  // GDAL's OSM driver reads all layers in one pass (interleaved).
  for (;;) {
    OGRLayer* layer = nullptr;
    std::unique_ptr<OGRFeature> f(ds->GetNextFeature(&layer, nullptr, nullptr, nullptr));
    if (!f) break;
    if (++out.featuresRead > maxFeatures)
      throw InputError(where + ": more than " + std::to_string(maxFeatures) +
                       " features; cut the extract to the place (osmium extract)");
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g || g->IsEmpty()) continue;
    OsmTags tags = tagsOf(*f);
    if (tags.kv.empty()) continue; // nothing we read
    const std::string name = layer ? layer->GetName() : "";
    extend(*g);
    const OGRwkbGeometryType type = wkbFlatten(g->getGeometryType());
    if (name == "points" && type == wkbPoint) {
      const auto* p = g->toPoint();
      out.nodes.push_back({idOf(*f, "osm_id"), std::move(tags), rd.point(p->getX(), p->getY())});
    } else if (name == "lines" && type == wkbLineString) {
      OsmLine l{idOf(*f, "osm_id"), std::move(tags), {}};
      const auto* ls = g->toLineString();
      for (int i = 0; i < ls->getNumPoints(); ++i)
        l.points.push_back(rd.point(ls->getX(i), ls->getY(i)));
      if (l.points.size() >= 2) out.lines.push_back(std::move(l));
    } else if (name == "multilinestrings" && type == wkbMultiLineString) {
      for (const OGRLineString* ls : *g->toMultiLineString()) {
        OsmLine l{idOf(*f, "osm_id"), tags, {}};
        for (int i = 0; i < ls->getNumPoints(); ++i)
          l.points.push_back(rd.point(ls->getX(i), ls->getY(i)));
        if (l.points.size() >= 2) out.lines.push_back(std::move(l));
      }
    } else if (name == "multipolygons" && (type == wkbMultiPolygon || type == wkbPolygon)) {
      OsmArea a;
      const std::int64_t way = idOf(*f, "osm_way_id");
      a.relation = way == 0;
      a.id = way ? way : idOf(*f, "osm_id");
      a.tags = std::move(tags);
      if (type == wkbPolygon)
        rd.polygon(*g->toPolygon(), a.polygons);
      else
        for (const OGRPolygon* p : *g->toMultiPolygon())
          rd.polygon(*p, a.polygons);
      if (!a.polygons.empty()) out.areas.push_back(std::move(a));
    }
  }
  if (CPLGetLastErrorType() >= CE_Failure)
    throw InputError(where + ": GDAL's OSM driver stopped reading it (" + detail::lastGdalError() +
                     ")");
  // The file's bounds (a PBF header's or an .osm's <bounds>), else the data's.
  out.bounds = any ? data : LonLatBox{};
  for (OGRLayer* layer : ds->GetLayers()) {
    OGREnvelope e;
    if (layer->GetExtent(&e, FALSE) == OGRERR_NONE && e.MaxX > e.MinX && e.MaxY > e.MinY &&
        std::abs(e.MinX) <= 180 && std::abs(e.MaxX) <= 180 && std::abs(e.MinY) <= 90 &&
        std::abs(e.MaxY) <= 90) {
      out.bounds = {e.MinX, e.MinY, e.MaxX, e.MaxY};
      break;
    }
  }
  if (!out.bounds.valid())
    throw InputError(where + ": the extract holds no feature Macchia reads (buildings, "
                             "highways, land use, natural, water, trees)");
  return out;
}

} // namespace macchia::geo
