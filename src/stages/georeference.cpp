#include "stages/georeference.hpp"

#include "geo/error.hpp"
#include "geo/noise.hpp"
#include "geo/osm_extract.hpp"
#include "geo/raster_source.hpp"
#include "geo/rasterize.hpp"
#include "geo/synthetic_terrain.hpp"
#include "geo/warp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace macchia {

namespace {

std::string boxText(const geo::LonLatBox& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "lon %.6f..%.6f, lat %.6f..%.6f", b.west, b.east, b.south,
                b.north);
  return buf;
}

// The local rectangle that holds a lon/lat box: its edges are projected at many
// points because meridians and parallels are curves in the local frame.
geo::GridSpec gridOver(const geo::LocalFrame& f, const geo::LonLatBox& b, double cellM,
                       const std::string& label) {
  double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    const double t = double(i) / n;
    const double lon = b.west + t * (b.east - b.west), lat = b.south + t * (b.north - b.south);
    for (const geo::LocalXY p : {f.toLocal(b.south, lon), f.toLocal(b.north, lon),
                                 f.toLocal(lat, b.west), f.toLocal(lat, b.east)}) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
      y1 = std::max(y1, p.y);
    }
  }
  geo::GridSpec g;
  g.cellM = cellM;
  // Sides beyond 2^30 cells would overflow int; far past any max_cells anyway.
  const double w = std::ceil((x1 - x0) / cellM - 1e-6), h = std::ceil((y1 - y0) / cellM - 1e-6);
  if (!(w < 1073741824.0 && h < 1073741824.0))
    throw InputError(label + " limits.max_cells: the scene grid would be " + shownNumber(w) +
                     " x " + shownNumber(h) + " cells at " + shownNumber(cellM) +
                     " m; raise frame.cell_m or narrow frame.extent_lonlat");
  g.width = std::max(1, int(w));
  g.height = std::max(1, int(h));
  // Centre the whole-cell grid on the box so both sides overhang alike.
  g.xMinM = 0.5 * (x0 + x1) - 0.5 * g.width * cellM;
  g.yMaxM = 0.5 * (y0 + y1) + 0.5 * g.height * cellM;
  return g;
}

} // namespace

// The default cell: the finer pixel spacing, but never under a quarter of the
// coarser one: near a pole a lon/lat raster's east-west spacing shrinks to
// centimetres, and a grid that fine would only invent detail (and take hours).
double finerSpacing(const geo::RasterSource& s) {
  const auto px = s.pixelSizeMeters();
  return std::max(std::min(px[0], px[1]), 0.25 * std::max(px[0], px[1]));
}

// A "nice" cell size: round spacings to 3 significant digits so that 30.0001 m
// from a projection round-trip becomes 30 m.
double roundCell(double c) {
  const double mag = std::pow(10.0, std::floor(std::log10(c)) - 2);
  return std::round(c / mag) * mag;
}

namespace {

// An area's land-use tag: its natural, landuse, leisure or water value, else
// "building" for a building; "" for none of these.
std::string landuseTag(const geo::OsmTags& t) {
  // An orchard of olive trees is an olive grove (the tag the table names).
  if (const std::string* l = t.get("landuse"); l && *l == "orchard")
    if (const std::string* k = t.get("trees"); k && *k == "olive_trees") return "trees=olive_trees";
  for (const char* key : {"natural", "landuse", "leisure", "water"})
    if (const std::string* v = t.get(key)) return std::string(key) + "=" + *v;
  if (t.get("building") || t.get("building:part")) return "building";
  return "";
}

OsmLayer osmLayer(const geo::OsmExtract& x, const geo::LocalFrame& frame,
                  const geo::GridSpec& grid) {
  OsmLayer out;
  out.areas = x.areas.size(), out.lines = x.lines.size(), out.nodes = x.nodes.size();
  out.bounds = x.bounds;
  auto local = [&](const geo::LonLat& p) { return frame.toLocal(p.lat, p.lon); };
  std::vector<std::pair<double, geo::LocalPolygon>> polys;
  std::map<std::string, int> codes;
  for (const geo::OsmArea& a : x.areas) {
    const std::string tag = landuseTag(a.tags);
    if (tag.empty()) continue;
    auto [it, added] = codes.emplace(tag, int(codes.size()));
    ++out.landuseAreas;
    for (const auto& rings : a.polygons) {
      geo::LocalPolygon p;
      for (const auto& r : rings) {
        geo::LocalRing lr;
        for (const geo::LonLat& q : r)
          lr.push_back(local(q));
        p.rings.push_back(std::move(lr));
      }
      polys.push_back({geo::polygonAreaM2(p), std::move(p)});
      polys.back().second.value = float(it->second + 1);
    }
  }
  // Larger first, so that the smaller area burnt after it wins (a park in a
  // residential district, a pool in a garden); ties in file order.
  std::stable_sort(polys.begin(), polys.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<geo::LocalPolygon> ordered;
  for (auto& [area, p] : polys)
    ordered.push_back(std::move(p));
  out.landuse = geo::rasterizePolygons(grid, ordered, std::numeric_limits<float>::quiet_NaN());
  out.tags.assign(codes.size(), "");
  for (const auto& [tag, k] : codes)
    out.tags[std::size_t(k)] = tag;
  auto tagOf = [](const geo::OsmTags& t, const char* k) {
    const std::string* v = t.get(k);
    return v ? *v : std::string();
  };
  const geo::GridSpec& dem = grid;
  for (const geo::OsmNode& n : x.nodes)
    if (const std::string* v = n.tags.get("natural"); v && *v == "tree") {
      const geo::LocalXY p = local(n.at);
      if (dem.contains(p.x, p.y))
        out.trees.push_back(
            {p, tagOf(n.tags, "genus"), tagOf(n.tags, "species"), tagOf(n.tags, "leaf_type")});
    }
  // A tree row: a tree at each vertex and every 8 m between them (a street's
  // plane trees, a windbreak's cypresses).
  constexpr double kRowSpacingM = 8.0;
  for (const geo::OsmLine& l : x.lines)
    if (const std::string* v = l.tags.get("natural"); v && *v == "tree_row") {
      const OsmTree like{
          {}, tagOf(l.tags, "genus"), tagOf(l.tags, "species"), tagOf(l.tags, "leaf_type")};
      for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
        const geo::LocalXY a = local(l.points[i]), b = local(l.points[i + 1]);
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        const int steps = std::max(1, int(std::ceil(len / kRowSpacingM)));
        for (int k = 0; k < steps + (i + 2 == l.points.size() ? 1 : 0); ++k) {
          const double f = double(k) / steps;
          const geo::LocalXY p{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
          if (!dem.contains(p.x, p.y)) continue;
          OsmTree t = like;
          t.at = p;
          out.trees.push_back(std::move(t));
        }
      }
    }
  auto isWater = [](const geo::OsmTags& t) {
    const std::string* n = t.get("natural");
    const std::string* l = t.get("landuse");
    const std::string* le = t.get("leisure");
    return (n && *n == "water") || (l && (*l == "reservoir" || *l == "basin")) ||
           (le && *le == "swimming_pool") || t.get("water");
  };
  for (const geo::OsmArea& a : x.areas) {
    const bool part = a.tags.get("building:part") != nullptr;
    const bool water = isWater(a.tags);
    if (!part && !a.tags.get("building") && !water) continue;
    for (const auto& rings : a.polygons) {
      OsmShape b{a.id, a.relation, part, a.tags, {}};
      for (const auto& r : rings) {
        std::vector<geo::LocalXY> lr;
        for (const geo::LonLat& q : r)
          lr.push_back(local(q));
        b.rings.push_back(std::move(lr));
      }
      if (b.rings.empty() || b.rings[0].size() < 3) continue;
      double cx = 0, cy = 0;
      for (const geo::LocalXY& p : b.rings[0])
        cx += p.x / double(b.rings[0].size()), cy += p.y / double(b.rings[0].size());
      if (dem.contains(cx, cy)) (water ? out.water : out.buildings).push_back(std::move(b));
    }
  }
  for (const geo::OsmLine& l : x.lines)
    if (l.tags.get("highway")) {
      // Kept when its box meets the frame (a way may cross it with no point inside).
      OsmWay w{l.id, l.tags, {}};
      double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
      for (const geo::LonLat& q : l.points) {
        w.points.push_back(local(q));
        x0 = std::min(x0, w.points.back().x), x1 = std::max(x1, w.points.back().x);
        y0 = std::min(y0, w.points.back().y), y1 = std::max(y1, w.points.back().y);
      }
      if (x1 >= dem.xMinM && x0 <= dem.xMaxM() && y1 >= dem.yMinM() && y0 <= dem.yMaxM)
        out.highways.push_back(std::move(w));
    }
  for (const geo::OsmLine& l : x.lines)
    if (const std::string* n = l.tags.get("natural"); n && *n == "coastline") {
      std::vector<geo::LocalXY> line;
      for (const geo::LonLat& q : l.points)
        line.push_back(local(q));
      out.coastline.push_back(std::move(line));
      ++out.coastlineWays;
    }
  return out;
}

} // namespace

struct Georeferencer::Sources {
  std::optional<geo::RasterSource> dem;
  std::optional<geo::RasterSource> image;
  std::optional<geo::RasterSource> landcover;
  std::optional<geo::OsmExtract> osm;
  std::vector<geo::RasterSource> custom; // in scene.rasters order
};

Georeferencer::~Georeferencer() = default;

Georeferencer::Georeferencer(const GeoreferenceOptions& scene)
    : scene_(scene)
    , sources_(std::make_unique<Sources>()) {
  const std::string sceneName = scene.fileLabel;
  auto toStrings = [](const std::vector<std::filesystem::path>& ps) {
    std::vector<std::string> out;
    for (const auto& p : ps)
      out.push_back(p.string());
    return out;
  };

  if (scene.dem) {
    sources_->dem = geo::RasterSource::mosaic(toStrings(scene.dem->paths), scene.dem->options);
    const int band = scene.dem->bands[0];
    if (band > sources_->dem->bandCount())
      throw InputError(sceneName + " dem.bands: band " + std::to_string(band) + " asked, but " +
                       scene.dem->pathsAsWritten[0] + " has " +
                       std::to_string(sources_->dem->bandCount()));
  }
  if (scene.image) {
    sources_->image = geo::RasterSource::open(scene.image->paths[0].string(), scene.image->options);
    if (scene.image->paths.size() > 1)
      throw InputError(sceneName + " image.paths: expected one image file, got " +
                       std::to_string(scene.image->paths.size()));
    const int have = sources_->image->bandCount();
    for (int b : scene.image->bands)
      if (b > have)
        throw InputError(sceneName + " image.path: expected an RGB image with at least 3 bands " +
                         "(image.bands asks for band " + std::to_string(b) + "), but " +
                         scene.image->pathsAsWritten[0] + " has " + std::to_string(have) +
                         (have == 1 ? " (a single-band raster: is this the DEM?)" : ""));
    if (!sources_->image->isByte(scene.image->bands[0]) && !scene.image->valueRange)
      throw InputError(sceneName + " image.value_range: " + scene.image->pathsAsWritten[0] +
                       " has " + sources_->image->dataType(scene.image->bands[0]) +
                       " bands; give the source values that map to 0 and 255, e.g. [0.0, 0.25]");
    for (std::size_t i = 0; i < scene.image->extraBands.size(); ++i)
      if (scene.image->extraBands[i] > have)
        throw InputError(sceneName + " image.extra_bands." + scene.image->extraBandNames[i] +
                         ": band " + std::to_string(scene.image->extraBands[i]) + " asked, but " +
                         scene.image->pathsAsWritten[0] + " has " + std::to_string(have));
  }

  if (scene.landcover) {
    std::vector<std::string> paths;
    for (const auto& p : scene.landcover->paths)
      paths.push_back(p.string());
    sources_->landcover = geo::RasterSource::mosaic(paths, scene.landcover->options);
    if (scene.landcover->bands[0] > sources_->landcover->bandCount())
      throw InputError(sceneName + " landcover.bands: band " +
                       std::to_string(scene.landcover->bands[0]) + " asked, but the map has " +
                       std::to_string(sources_->landcover->bandCount()));
  }

  if (scene.osm) {
    sources_->osm = geo::readOsmExtract(scene.osm->path.string(), sceneName + " osm.path");
    // OSM is WGS 84: over a raster whose CRS names only an ellipsoid, no
    // datum shift is applied and the two lie apart by the datum's shift.
    auto check = [&](const std::optional<geo::RasterSource>& r, const char* key,
                     const RasterInput& in) {
      if (!r || !r->crsLacksDatum()) return;
      plan_.warnings.push_back(
          sceneName + " " + key + ": " + in.pathsAsWritten[0] + "'s CRS (" + r->crsName() +
          ") names no datum (\"" + r->datumName() +
          "\"), so no datum shift to WGS 84 is applied: the OpenStreetMap extract (WGS 84) will "
          "lie apart from it by that datum's shift, typically 50-300 m (89 m median on a real "
          "national DTM on the International 1924 ellipsoid). Give its real CRS as " +
          key + ".assign_crs (e.g. \"EPSG:23033\", ED50 / UTM 33N)");
    };
    if (scene.dem) check(sources_->dem, "dem", *scene.dem);
    if (scene.image) check(sources_->image, "image", *scene.image);
  }

  for (const CustomRaster& r : scene.rasters) {
    std::vector<std::string> paths;
    for (const auto& p : r.input.paths)
      paths.push_back(p.string());
    sources_->custom.push_back(geo::RasterSource::mosaic(paths, r.input.options));
    if (r.input.bands[0] > sources_->custom.back().bandCount())
      throw InputError(sceneName + " rasters." + r.name + ".bands: band " +
                       std::to_string(r.input.bands[0]) + " asked, but the raster has " +
                       std::to_string(sources_->custom.back().bandCount()));
  }

  if (scene.synthetic) {
    const SyntheticInput& syn = *scene.synthetic;
    plan_.frame = scene.frame.projection == geo::Projection::Utm
                      ? geo::LocalFrame::utm(syn.originLat, syn.originLon)
                      : geo::LocalFrame::enu(syn.originLat, syn.originLon);
    plan_.demGrid = {syn.width, syn.height, -0.5 * syn.width * syn.cellM,
                     0.5 * syn.height * syn.cellM, syn.cellM};
    geo::LonLatBox b{180, 90, -180, -90};
    const auto& g = plan_.demGrid;
    for (int i = 0; i <= 16; ++i)
      for (int j = 0; j <= 16; ++j) {
        if (i != 0 && i != 16 && j != 0 && j != 16) continue;
        const geo::LonLat p =
            plan_.frame.toLonLat(g.xMinM + g.widthM() * i / 16.0, g.yMaxM - g.heightM() * j / 16.0);
        b = {std::min(b.west, p.lon), std::min(b.south, p.lat), std::max(b.east, p.lon),
             std::max(b.north, p.lat)};
      }
    plan_.extent = b;
  } else {
    const geo::LonLatBox demBox = sources_->dem->boundsLonLat();
    geo::LonLatBox extent = demBox;
    if (sources_->image) {
      const geo::LonLatBox imgBox = sources_->image->boundsLonLat();
      extent = demBox.intersect(imgBox);
      if (!extent.valid())
        throw InputError(sceneName + ": the DEM and the image do not overlap: DEM " +
                         boxText(demBox) + "; image " + boxText(imgBox));
    }
    if (sources_->landcover) {
      // The map's ground, where it has the classes (a DEM-only scene's extent).
      const geo::LonLatBox lcBox = sources_->landcover->boundsLonLat();
      const geo::LonLatBox both = extent.intersect(lcBox);
      if (!both.valid())
        throw InputError(sceneName + " landcover: " + scene.landcover->pathsAsWritten[0] +
                         " does not overlap the " + (sources_->image ? "DEM and image " : "DEM ") +
                         boxText(extent) + ": it covers " + boxText(lcBox));
      extent = both;
    }
    if (sources_->osm) {
      // The ground the extract covers: beyond its bounds OSM says nothing.
      const geo::LonLatBox both = extent.intersect(sources_->osm->bounds);
      if (!both.valid())
        throw InputError(sceneName + " osm.path: " + scene.osm->pathAsWritten +
                         " does not overlap the DEM" + (sources_->image ? " and image " : " ") +
                         boxText(extent) + ": it covers " + boxText(sources_->osm->bounds));
      extent = both;
    }
    if (scene.frame.extent) {
      const geo::LonLatBox given = *scene.frame.extent;
      const geo::LonLatBox inside = given.intersect(demBox);
      const double tol = 1e-9;
      if (inside.west > given.west + tol || inside.east < given.east - tol ||
          inside.south > given.south + tol || inside.north < given.north - tol)
        throw InputError(sceneName + " frame.extent_lonlat: " + boxText(given) +
                         " reaches outside the DEM " + boxText(demBox));
      if (sources_->image && !given.intersect(sources_->image->boundsLonLat()).valid())
        throw InputError(sceneName + " frame.extent_lonlat: " + boxText(given) +
                         " does not overlap the image " + boxText(sources_->image->boundsLonLat()));
      extent = given;
    }
    if (sources_->landcover && !extent.intersect(sources_->landcover->boundsLonLat()).valid())
      throw InputError(sceneName + " frame.extent_lonlat: " + boxText(extent) +
                       " does not overlap the landcover map " +
                       boxText(sources_->landcover->boundsLonLat()));
    plan_.extent = extent;
    const geo::LonLat c = extent.centre();
    plan_.frame = scene.frame.projection == geo::Projection::Utm
                      ? geo::LocalFrame::utm(c.lat, c.lon)
                      : geo::LocalFrame::enu(c.lat, c.lon);
    double cell = scene.frame.cellM.value_or(0.0);
    if (cell <= 0) {
      cell = finerSpacing(*sources_->dem);
      if (sources_->image) cell = std::min(cell, finerSpacing(*sources_->image));
      cell = roundCell(cell);
    }
    plan_.demGrid = gridOver(plan_.frame, extent, cell, sceneName);
  }

  for (std::size_t i = 0; i < scene.rasters.size(); ++i)
    if (!sources_->custom[i].boundsLonLat().intersect(plan_.extent).valid())
      throw InputError(sceneName + " rasters." + scene.rasters[i].name + ": " +
                       scene.rasters[i].input.pathsAsWritten[0] +
                       " does not overlap the scene extent " + boxText(plan_.extent));

  if (sources_->dem && !sources_->dem->hasDataIn(plan_.extent, scene.dem->bands[0]))
    throw InputError(sceneName + " dem: " + scene.dem->pathsAsWritten[0] +
                     (scene.dem->paths.size() > 1 ? " (and the other tiles)" : "") +
                     ": no valid value inside the scene extent (all nodata)");

  const geo::GridSpec& g = plan_.demGrid;
  if (g.cells() > scene.limits.maxCells)
    throw InputError(sceneName + " limits.max_cells: the scene grid would be " +
                     std::to_string(g.width) + " x " + std::to_string(g.height) + " = " +
                     std::to_string(g.cells()) + " cells at " + std::to_string(g.cellM) +
                     " m, over the limit of " + std::to_string(scene.limits.maxCells) +
                     "; raise frame.cell_m, narrow frame.extent_lonlat or raise the limit");

  if (sources_->image) {
    // The image keeps its own resolution, snapped to a whole ratio of the DEM
    // cell so both grids share the same extent and origin.
    const double res = scene.frame.imageOnDemGrid ? g.cellM : finerSpacing(*sources_->image);
    geo::GridSpec ig = g;
    if (res <= g.cellM) {
      const int k = std::max(1, int(std::lround(g.cellM / res)));
      ig.cellM = g.cellM / k;
      ig.width = g.width * k;
      ig.height = g.height * k;
    } else {
      const int k = std::max(1, int(std::lround(res / g.cellM)));
      ig.cellM = g.cellM * k;
      ig.width = (g.width + k - 1) / k;
      ig.height = (g.height + k - 1) / k;
    }
    if (ig.cells() > scene.limits.maxImagePixels)
      throw InputError(sceneName + " limits.max_image_pixels: the co-registered image would be " +
                       std::to_string(ig.width) + " x " + std::to_string(ig.height) +
                       " pixels, over the limit of " + std::to_string(scene.limits.maxImagePixels));
    plan_.imageGrid = ig;
  }
}

// Marks each cell data, nodata or outside the DEM's rectangle. Heights beyond
// +-12000 m are a nodata value the file does not declare: an error naming the
// file, or (implausible = "nodata") holes like the others.
void Georeferencer::markDemCells(Georeferenced& out) const {
  geo::Grid<float>& z = out.elevationM;
  std::size_t implausible = 0;
  float example = 0.0f;
  for (float& v : z.values())
    if (!std::isnan(v) && !(std::abs(v) <= kPlausibleHeightM)) {
      if (implausible++ == 0) example = v;
      if (scene_.implausible == Implausible::Nodata) v = std::numeric_limits<float>::quiet_NaN();
    }
  if (implausible && scene_.implausible == Implausible::Error) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", double(example));
    throw InputError(scene_.fileLabel + " dem: " + scene_.dem->pathsAsWritten[0] +
                     (scene_.dem->paths.size() > 1 ? " (and the other tiles)" : "") + ": " +
                     std::to_string(implausible) + " of " + std::to_string(z.values().size()) +
                     " grid cells hold heights beyond +-12000 m (e.g. " + buf +
                     "): a nodata value the file does not declare? Give it as dem.nodata, or "
                     "set dem.implausible = \"nodata\"");
  }
  out.dem.implausibleCells = implausible;
  out.demCells = geo::Grid<std::uint8_t>(z.spec(), kDemData);
  std::size_t holes = 0;
  for (float v : z.values())
    holes += std::isnan(v);
  if (holes == 0) return;
  const geo::Grid<std::uint8_t> inside =
      geo::sourceFootprint(*sources_->dem, plan_.frame, z.spec());
  for (std::size_t i = 0; i < z.values().size(); ++i) {
    if (!std::isnan(z.values()[i])) continue;
    const bool in = inside.values()[i];
    out.demCells.values()[i] = in ? kDemNodata : kDemOutside;
    (in ? out.dem.nodataCells : out.dem.outsideCells)++;
  }
}

Georeferenced Georeferencer::run(const ProgressFn& progress) const {
  Georeferenced out;
  out.frame = plan_.frame;
  out.extent = plan_.extent;
  const double imageShare = sources_->image ? 0.4 : 0.0;
  auto part = [&](double lo, double hi) -> ProgressFn {
    if (!progress) return {};
    return [=](double f) { progress(lo + f * (hi - lo)); };
  };

  if (scene_.synthetic) {
    geo::SyntheticTerrainParams p = scene_.synthetic->params;
    p.seed = geo::mix64(scene_.seed ^ 0x7465727261696Eull); // stream "terrain"
    out.elevationM = geo::makeSyntheticTerrain(plan_.demGrid, p);
    out.dem.sources = {"synthetic fBm"};
    out.demCells = geo::Grid<std::uint8_t>(plan_.demGrid, kDemData);
  } else {
    auto bands = geo::warpToLocal(*sources_->dem, {scene_.dem->bands[0]}, plan_.frame,
                                  plan_.demGrid, scene_.dem->resampling, part(0, 0.6 - imageShare));
    out.elevationM = std::move(bands[0]);
    out.dem.sources = scene_.dem->pathsAsWritten;
    markDemCells(out);
  }
  out.dem.minM = std::numeric_limits<double>::max();
  out.dem.maxM = std::numeric_limits<double>::lowest();
  for (float v : out.elevationM.values())
    if (!std::isnan(v)) {
      out.dem.minM = std::min(out.dem.minM, double(v));
      out.dem.maxM = std::max(out.dem.maxM, double(v));
    }
  if (out.dem.minM > out.dem.maxM) out.dem.minM = out.dem.maxM = 0.0; // all holes: checked later

  if (sources_->image) {
    const RasterInput& in = *scene_.image;
    auto bands = geo::warpToLocal(*sources_->image, in.bands, plan_.frame, *plan_.imageGrid,
                                  in.resampling, part(0.6 - imageShare, 0.6));
    const double lo = in.valueRange ? (*in.valueRange)[0] : 0.0;
    const double hi = in.valueRange ? (*in.valueRange)[1] : 255.0;
    ImageLayer img = geo::toRgbImage(bands, lo, hi);
    if (img.validPixels == 0)
      throw InputError(scene_.fileLabel + " image: " + in.pathsAsWritten[0] +
                       " has no valid pixel inside the scene extent");
    if (!in.extraBands.empty()) {
      // In the file's own units (reflectance, DN): indices and the forest need no 0..255.
      auto extra = geo::warpToLocal(*sources_->image, in.extraBands, plan_.frame, *plan_.imageGrid,
                                    in.resampling);
      for (std::size_t i = 0; i < extra.size(); ++i) {
        for (float& v : extra[i].values())
          if (!std::isfinite(v) || std::abs(v) > 1e15f) v = std::numeric_limits<float>::quiet_NaN();
        img.extra.emplace_back(in.extraBandNames[i], std::move(extra[i]));
      }
    }
    out.image = std::move(img);
  }

  if (sources_->landcover) {
    // Classes, never blended: the most frequent under a cell where the map is
    // finer than the grid, the nearest where it is coarser.
    // On the image's grid when there is one (the class map's grid), else the DEM's.
    const geo::GridSpec& grid = plan_.imageGrid ? *plan_.imageGrid : plan_.demGrid;
    const double res = finerSpacing(*sources_->landcover);
    const geo::Resampling how =
        res < 0.75 * grid.cellM ? geo::Resampling::Mode : geo::Resampling::Nearest;
    auto bands = geo::warpToLocal(*sources_->landcover, {scene_.landcover->bands[0]}, plan_.frame,
                                  grid, how);
    for (float& v : bands[0].values())
      if (!std::isfinite(v) || std::abs(v) > 1e15f) v = std::numeric_limits<float>::quiet_NaN();
    out.landcover = std::move(bands[0]);
    out.landcoverCellM = res;
  }

  if (sources_->osm)
    out.osm =
        osmLayer(*sources_->osm, plan_.frame, plan_.imageGrid ? *plan_.imageGrid : plan_.demGrid);

  for (std::size_t i = 0; i < scene_.rasters.size(); ++i) {
    const CustomRaster& r = scene_.rasters[i];
    auto bands = geo::warpToLocal(sources_->custom[i], {r.input.bands[0]}, plan_.frame,
                                  plan_.demGrid, r.input.resampling);
    // Infinities and 1e38-style fill values are holes too: weights need finite inputs.
    for (float& v : bands[0].values())
      if (!std::isfinite(v) || std::abs(v) > 1e15f) v = std::numeric_limits<float>::quiet_NaN();
    geo::fillHoles(bands[0], (scene_.fileLabel + " rasters." + r.name).c_str());
    out.custom.emplace(r.name, std::move(bands[0]));
  }

  if (progress) progress(1.0);
  return out;
}

} // namespace macchia
