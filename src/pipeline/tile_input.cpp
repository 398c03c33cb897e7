#include "pipeline/tile_input.hpp"

#include "cache/binary_io.hpp"
#include "cache/hasher.hpp"
#include "cache/stage_codec.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "pipeline/code_hash.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace macchia {

namespace {

WindowM grown(const WindowM& m, double by) {
  return {m.x0 - by, m.y0 - by, m.x1 + by, m.y1 + by};
}

// The cells of g covering m: the corner moves by whole cells, so a cell of
// the cut is the island's cell, with the island's value.
template <class T> geo::Grid<T> cut(const geo::Grid<T>& g, const WindowM& m) {
  if (g.empty()) return {};
  const geo::GridSpec& s = g.spec();
  const int c0 = std::clamp(int(std::floor((m.x0 - s.xMinM) / s.cellM)), 0, s.width);
  const int c1 = std::clamp(int(std::ceil((m.x1 - s.xMinM) / s.cellM)), c0, s.width);
  const int r0 = std::clamp(int(std::floor((s.yMaxM - m.y1) / s.cellM)), 0, s.height);
  const int r1 = std::clamp(int(std::ceil((s.yMaxM - m.y0) / s.cellM)), r0, s.height);
  geo::GridSpec o{c1 - c0, r1 - r0, s.xMinM + c0 * s.cellM, s.yMaxM - r0 * s.cellM, s.cellM};
  geo::Grid<T> out(o);
  for (int r = 0; r < o.height; ++r)
    std::copy_n(g.row(r0 + r) + c0, o.width, out.row(r));
  return out;
}

bool reaches(const std::vector<geo::LocalXY>& pts, const WindowM& m) {
  return std::any_of(pts.begin(), pts.end(), [&](const geo::LocalXY& p) {
    return p.x >= m.x0 && p.x <= m.x1 && p.y >= m.y0 && p.y <= m.y1;
  });
}
// A ring reaches in when its bounding box does (a coast ring round the window
// has no point inside it).
bool boxReaches(const std::vector<geo::LocalXY>& pts, const WindowM& m) {
  if (pts.empty()) return false;
  double x0 = pts[0].x, x1 = x0, y0 = pts[0].y, y1 = y0;
  for (const auto& p : pts)
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  return x1 >= m.x0 && x0 <= m.x1 && y1 >= m.y0 && y0 <= m.y1;
}

std::vector<geo::RegionPolygon> reachingPolygons(const std::vector<geo::RegionPolygon>& ps,
                                                 const WindowM& m) {
  std::vector<geo::RegionPolygon> out;
  for (const auto& p : ps)
    if (boxReaches(p.outer.points, m)) out.push_back(p);
  return out;
}

constexpr char kMagic[8] = {'M', 'A', 'C', 'T', 'I', 'L', 'E', '\0'};
constexpr std::uint32_t kVersion = 4; // 2: the sky view; 3: the town; 4: the de-lit image

} // namespace

scatter::RegionGrid TileInput::islandRegions() const {
  return scatter::RegionGrid::over(island, regionM);
}
scatter::RegionGrid TileInput::haloRegions() const {
  return islandRegions().window(halo.col0, halo.row0, halo.cols, halo.rows);
}
scatter::RegionGrid TileInput::coreRegions() const {
  return islandRegions().window(core.col0, core.row0, core.cols, core.rows);
}

Georeferenced cutGeoreferenced(const Georeferenced& geo, const WindowM& window, int marginCells) {
  const WindowM m = grown(window, marginCells * geo.elevationM.spec().cellM);
  Georeferenced out;
  out.frame = geo.frame;
  out.extent = geo.extent;
  out.elevationM = cut(geo.elevationM, m);
  out.demCells = cut(geo.demCells, m);
  out.demSea = cut(geo.demSea, m);
  out.terrain.slopeDeg = cut(geo.terrain.slopeDeg, m);
  out.terrain.aspectDeg = cut(geo.terrain.aspectDeg, m);
  if (geo.image) {
    ImageLayer img;
    img.rgb = cut(geo.image->rgb, m);
    img.valid = cut(geo.image->valid, m);
    for (const auto v : img.valid.values())
      img.validPixels += v != 0;
    for (const auto& [name, band] : geo.image->extra)
      img.extra.emplace_back(name, cut(band, m));
    out.image = std::move(img);
  }
  if (geo.landcover) out.landcover = cut(*geo.landcover, m);
  out.landcoverCellM = geo.landcoverCellM;
  if (geo.osm) {
    const OsmLayer& o = *geo.osm;
    OsmLayer c;
    c.landuse = cut(o.landuse, m);
    c.tags = o.tags;
    for (const auto& l : o.coastline)
      if (boxReaches(l, m)) c.coastline.push_back(l);
    for (const auto& t : o.trees)
      if (reaches({t.at}, m)) c.trees.push_back(t);
    for (const auto& b : o.buildings)
      if (!b.rings.empty() && boxReaches(b.rings[0], m)) c.buildings.push_back(b);
    for (const auto& b : o.water)
      if (!b.rings.empty() && boxReaches(b.rings[0], m)) c.water.push_back(b);
    // The streets that clear a tile reach beyond it (kTileRoadReachM).
    const WindowM streets =
        grown(window, std::max(marginCells * geo.elevationM.spec().cellM, kTileRoadReachM));
    for (const auto& h : o.highways)
      if (boxReaches(h.points, streets)) c.highways.push_back(h);
    c.areas = o.areas, c.lines = o.lines, c.nodes = o.nodes;
    c.landuseAreas = o.landuseAreas, c.coastlineWays = o.coastlineWays;
    c.bounds = o.bounds;
    out.osm = std::move(c);
  }
  out.dem = geo.dem;
  for (const auto& [name, grid] : geo.custom)
    out.custom.emplace(name, cut(grid, m));
  return out;
}

Classification cutClassification(const Classification& c, const WindowM& window, double marginM) {
  const WindowM m = grown(window, marginM);
  Classification out = c; // the figures of the island's classification
  out.corrected = cut(c.corrected, m);
  out.classMap = cut(c.classMap, m);
  for (auto& g : out.weights.perClass)
    g = {};
  for (std::size_t k = 0; k < c.weights.perClass.size(); ++k)
    out.weights.perClass[k] = cut(c.weights.perClass[k], m);
  out.weights.coverage = cut(c.weights.coverage, m);
  return out;
}

geo::Grid<std::uint8_t> cutBytes(const geo::Grid<std::uint8_t>& g, const WindowM& window,
                                 double marginM) {
  return cut(g, grown(window, marginM));
}

std::optional<Texturing::DeLit> cutDeLit(const std::optional<Texturing::DeLit>& d,
                                         const WindowM& window, double marginM) {
  if (!d) return std::nullopt;
  Texturing::DeLit out = *d; // the island's sun and figures
  out.albedo = cut(d->albedo, grown(window, marginM));
  return out;
}

classify::Coast cutCoast(const classify::Coast& c, const WindowM& window, double marginM) {
  const WindowM m = grown(window, marginM);
  classify::Coast out;
  out.sea = cut(c.sea, m);
  out.distanceToShoreM = cut(c.distanceToShoreM, m);
  out.classInfluence = cut(c.classInfluence, m);
  out.land = reachingPolygons(c.land, m);
  out.coastLengthM = c.coastLengthM;
  out.landAreaM2 = c.landAreaM2;
  out.seaFraction = c.seaFraction;
  out.rings = c.rings;
  out.lakeIds = cut(c.lakeIds, m);
  for (const auto& l : c.lakes) {
    classify::LakeShore s = l;
    s.water = reachingPolygons(l.water, m);
    out.lakes.push_back(std::move(s));
  }
  out.water = cut(c.water, m);
  return out;
}

TileInput cutTileInput(const std::string& id, const geo::GridSpec& island, double regionM,
                       const RegionWindow& core, const RegionWindow& halo, const Georeferenced& geo,
                       const std::optional<Classification>& classes, const classify::Coast& coast,
                       const geo::Grid<std::uint8_t>& skyView,
                       const std::vector<town::Building>* buildings,
                       const std::optional<Texturing::DeLit>& delit) {
  TileInput in;
  in.id = id;
  in.island = island;
  in.regionM = regionM;
  in.core = core;
  in.halo = halo;
  const WindowM m = windowMetres(island, regionM, halo);
  const double marginM = kTileMarginCells * island.cellM;
  in.geo = cutGeoreferenced(geo, m, kTileMarginCells);
  if (classes) in.classes = cutClassification(*classes, m, marginM);
  in.coast = cutCoast(coast, m, marginM);
  in.skyView = cutBytes(skyView, m, marginM);
  in.delit = cutDeLit(delit, m, marginM);
  if (in.delit && !(in.delit->albedo.spec() == in.geo.elevationM.spec()))
    throw std::logic_error("cutTileInput: the de-lit image is not on the DEM's cells");
  in.town = buildings != nullptr;
  if (buildings) {
    const WindowM reach = grown(m, marginM);
    for (const town::Building& b : *buildings) {
      std::vector<geo::LocalXY> corners;
      for (const auto& k : b.corners())
        corners.push_back({k[0], k[1]});
      if (boxReaches(corners, reach)) in.buildings.push_back(b);
    }
  }
  if (!(in.skyView.spec() == in.geo.elevationM.spec()))
    throw std::logic_error("cutTileInput: the sky view is not on the DEM's cells");
  return in;
}

std::uint64_t writeTileInput(const std::filesystem::path& path, const TileInput& in) {
  cache::Writer w;
  for (char ch : kMagic)
    w.pod(ch);
  w.pod(kVersion);
  w.str(codeHash());
  w.str(in.id);
  w.pod(in.island);
  w.pod(in.regionM);
  w.pod(in.core);
  w.pod(in.halo);
  w.vec(cache::encode(in.geo));
  w.grid(in.geo.terrain.slopeDeg);
  w.grid(in.geo.terrain.aspectDeg);
  w.grid(in.skyView);
  w.pod(std::uint8_t(in.town));
  w.vec(in.buildings);
  w.pod(std::uint8_t(in.delit.has_value()));
  if (in.delit) {
    const auto& d = *in.delit;
    for (double v : {d.sunAzimuthDeg, d.sunElevationDeg, d.imageHillshadeR, d.albedoHillshadeR,
                     d.albedoHillshadeRWithinClass})
      w.pod(v);
    w.grid(d.albedo);
  }
  w.pod(std::uint8_t(in.classes ? 1 : 0));
  if (in.classes) w.vec(cache::encode(*in.classes));
  w.vec(cache::encode(in.coast));
  const std::filesystem::path tmp = path.string() + ".tmp";
  const auto& b = w.buffer();
  geo::writeWholeFile(tmp.string(), b.data(), b.size());
  std::filesystem::rename(tmp, path);
  return cache::Hasher().bytes(b.data(), b.size()).digest();
}

TileInput readTileInput(const std::filesystem::path& path, const ClassifyOptions& classify,
                        std::optional<std::uint64_t> key) {
  const std::string text =
      geo::readRegularFile(path.string(), std::uintmax_t(1) << 40, "tile input");
  const std::vector<char> bytes(text.begin(), text.end());
  const auto bad = [&](const std::string& what) { return InputError(path.string() + ": " + what); };
  if (key && cache::Hasher().bytes(bytes.data(), bytes.size()).digest() != *key)
    throw bad("damaged or changed since the plan (its bytes are not those plan.json names): run "
              "macchia plan again");
  try {
    cache::Reader r(bytes);
    char magic[8];
    for (char& ch : magic)
      ch = r.pod<char>();
    if (std::memcmp(magic, kMagic, 8) != 0) throw bad("not a tile input of macchia plan");
    if (r.pod<std::uint32_t>() != kVersion) throw bad("a tile input of another version");
    if (r.str() != codeHash())
      throw bad("written by another build of macchia: run macchia plan again with this one");
    TileInput in;
    in.id = r.str();
    in.island = r.pod<geo::GridSpec>();
    in.regionM = r.pod<double>();
    in.core = r.pod<RegionWindow>();
    in.halo = r.pod<RegionWindow>();
    const geo::GridSpec& g = in.island;
    if (!(g.width >= 1 && g.width <= 1'000'000 && g.height >= 1 && g.height <= 1'000'000 &&
          std::isfinite(g.xMinM) && std::isfinite(g.yMaxM) && g.cellM > 0 && g.cellM <= 1e5 &&
          in.regionM >= 1 && in.regionM <= 1e5))
      throw bad("its island grid or region size is not a plan's");
    const scatter::RegionGrid regions = in.islandRegions();
    for (const RegionWindow* w : {&in.core, &in.halo})
      if (!(w->col0 >= 0 && w->row0 >= 0 && w->cols >= 1 && w->rows >= 1 &&
            w->cols <= regions.cols - w->col0 && w->rows <= regions.rows - w->row0))
        throw bad("its core or halo is not a window of the island's regions");
    in.geo = cache::decodeGeoreferenced(r.vec<char>());
    in.geo.terrain.slopeDeg = r.grid<float>();
    in.geo.terrain.aspectDeg = r.grid<float>();
    in.skyView = r.grid<std::uint8_t>();
    in.town = r.pod<std::uint8_t>() != 0;
    in.buildings = r.vec<town::Building>();
    for (const town::Building& b : in.buildings)
      if (!(std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.headingRad) &&
            b.widthM > 0 && b.widthM < 1000 && b.depthM > 0 && b.depthM < 1000 &&
            b.wall < town::kWallColours.size() && std::uint8_t(b.roof) <= 1 && b.storeys >= 1 &&
            b.storeys <= 6))
        throw bad("a building with sizes out of range");
    if (r.pod<std::uint8_t>() != 0) {
      Texturing::DeLit d;
      for (double* v : {&d.sunAzimuthDeg, &d.sunElevationDeg, &d.imageHillshadeR,
                        &d.albedoHillshadeR, &d.albedoHillshadeRWithinClass})
        *v = r.pod<double>();
      d.albedo = r.grid<geo::Rgb8>();
      if (!(d.albedo.spec() == in.geo.elevationM.spec()))
        throw bad("its de-lit image is not on its DEM's cells");
      in.delit = std::move(d);
    }
    if (r.pod<std::uint8_t>()) in.classes = cache::decodeClassification(r.vec<char>(), classify);
    in.coast = cache::decodeCoast(r.vec<char>());
    if (!r.atEnd()) throw bad("bytes after its end");
    return in;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw bad(std::string("damaged (") + e.what() + ")");
  }
}

} // namespace macchia
