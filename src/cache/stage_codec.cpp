#include "cache/stage_codec.hpp"

#include "cache/binary_io.hpp"

#include <stdexcept>

namespace macchia::cache {

namespace {

void putRing(Writer& w, const geo::Ring& r) {
  w.vec(r.points);
}
geo::Ring getRing(Reader& r) {
  return geo::Ring{r.vec<geo::LocalXY>()};
}

template <class T> void putGrids(Writer& w, const std::vector<geo::Grid<T>>& gs) {
  w.pod(std::uint64_t(gs.size()));
  for (const auto& g : gs)
    w.grid(g);
}
template <class T> std::vector<geo::Grid<T>> getGrids(Reader& r) {
  std::vector<geo::Grid<T>> gs(r.count(8));
  for (auto& g : gs)
    g = r.grid<T>();
  return gs;
}

void putTags(Writer& w, const geo::OsmTags& t) {
  w.pod(std::uint64_t(t.kv.size()));
  for (const auto& [k, v] : t.kv)
    w.str(k), w.str(v);
}
geo::OsmTags getTags(Reader& r) {
  geo::OsmTags t;
  t.kv.resize(r.count(16));
  for (auto& [k, v] : t.kv)
    k = r.str(), v = r.str();
  return t;
}

} // namespace

std::vector<char> encode(const Georeferenced& g) {
  Writer w;
  w.pod(g.frame.projection());
  w.pod(g.frame.originLat());
  w.pod(g.frame.originLon());
  w.pod(g.extent);
  w.grid(g.elevationM);
  w.grid(g.demCells);
  w.pod(std::uint8_t(g.image ? 1 : 0));
  if (g.image) {
    w.grid(g.image->rgb);
    w.grid(g.image->valid);
    w.pod(std::uint64_t(g.image->validPixels));
    w.pod(std::uint64_t(g.image->extra.size()));
    for (const auto& [name, band] : g.image->extra) {
      w.str(name);
      w.grid(band);
    }
  }
  w.pod(std::uint8_t(g.landcover ? 1 : 0));
  if (g.landcover) w.grid(*g.landcover), w.pod(g.landcoverCellM);
  w.pod(std::uint8_t(g.osm ? 1 : 0));
  if (g.osm) {
    const OsmLayer& o = *g.osm;
    w.grid(o.landuse);
    w.pod(std::uint64_t(o.tags.size()));
    for (const auto& t : o.tags)
      w.str(t);
    w.pod(std::uint64_t(o.coastline.size()));
    for (const auto& l : o.coastline)
      w.vec(l);
    for (const std::size_t n : {o.areas, o.lines, o.nodes, o.landuseAreas, o.coastlineWays})
      w.pod(std::uint64_t(n));
    w.pod(std::uint64_t(o.trees.size()));
    for (const OsmTree& t : o.trees)
      w.pod(t.at), w.str(t.genus), w.str(t.species), w.str(t.leafType);
    w.pod(o.bounds);
    for (const auto* shapes : {&o.buildings, &o.water}) {
      w.pod(std::uint64_t(shapes->size()));
      for (const OsmShape& b : *shapes) {
        w.pod(b.id), w.pod(std::uint8_t(b.relation)), w.pod(std::uint8_t(b.part));
        putTags(w, b.tags);
        w.pod(std::uint64_t(b.rings.size()));
        for (const auto& r : b.rings)
          w.vec(r);
      }
    }
    w.pod(std::uint64_t(o.highways.size()));
    for (const OsmWay& h : o.highways) {
      w.pod(h.id);
      putTags(w, h.tags);
      w.vec(h.points);
    }
  }
  w.pod(g.dem.minM);
  w.pod(g.dem.maxM);
  w.pod(std::uint64_t(g.dem.nodataCells));
  w.pod(std::uint64_t(g.dem.outsideCells));
  w.pod(std::uint64_t(g.dem.implausibleCells));
  w.pod(std::uint64_t(g.dem.sources.size()));
  for (const auto& s : g.dem.sources)
    w.str(s);
  w.pod(std::uint64_t(g.custom.size()));
  for (const auto& [name, grid] : g.custom) {
    w.str(name);
    w.grid(grid);
  }
  return std::move(w.buffer());
}

Georeferenced decodeGeoreferenced(const std::vector<char>& bytes) {
  Reader r(bytes);
  Georeferenced g;
  const auto p = r.pod<geo::Projection>();
  const double lat = r.pod<double>(), lon = r.pod<double>();
  g.frame =
      p == geo::Projection::Utm ? geo::LocalFrame::utm(lat, lon) : geo::LocalFrame::enu(lat, lon);
  g.extent = r.pod<geo::LonLatBox>();
  g.elevationM = r.grid<float>();
  g.demCells = r.grid<std::uint8_t>();
  if (r.pod<std::uint8_t>()) {
    ImageLayer img;
    img.rgb = r.grid<geo::Rgb8>();
    img.valid = r.grid<std::uint8_t>();
    img.validPixels = r.pod<std::uint64_t>();
    const auto bands = r.count(8);
    for (std::size_t i = 0; i < bands; ++i) {
      std::string name = r.str();
      img.extra.emplace_back(std::move(name), r.grid<float>());
      if (!(img.extra.back().second.spec() == img.rgb.spec()))
        throw std::runtime_error("cache: an image band's grid differs from the image's");
    }
    g.image = std::move(img);
  }
  if (r.pod<std::uint8_t>()) g.landcover = r.grid<float>(), g.landcoverCellM = r.pod<double>();
  if (r.pod<std::uint8_t>()) {
    OsmLayer o;
    o.landuse = r.grid<float>();
    o.tags.resize(r.count(8));
    for (auto& t : o.tags)
      t = r.str();
    o.coastline.resize(r.count(8));
    for (auto& l : o.coastline)
      l = r.vec<geo::LocalXY>();
    for (std::size_t* n : {&o.areas, &o.lines, &o.nodes, &o.landuseAreas, &o.coastlineWays})
      *n = r.pod<std::uint64_t>();
    o.trees.resize(r.count(20));
    for (OsmTree& t : o.trees) {
      t.at = r.pod<geo::LocalXY>();
      t.genus = r.str(), t.species = r.str(), t.leafType = r.str();
    }
    o.bounds = r.pod<geo::LonLatBox>();
    for (auto* shapes : {&o.buildings, &o.water}) {
      shapes->resize(r.count(8 + 2 + 16));
      for (OsmShape& b : *shapes) {
        b.id = r.pod<std::int64_t>();
        b.relation = r.pod<std::uint8_t>() != 0, b.part = r.pod<std::uint8_t>() != 0;
        b.tags = getTags(r);
        b.rings.resize(r.count(8));
        for (auto& ring : b.rings)
          ring = r.vec<geo::LocalXY>();
      }
    }
    o.highways.resize(r.count(8 + 16));
    for (OsmWay& h : o.highways) {
      h.id = r.pod<std::int64_t>();
      h.tags = getTags(r);
      h.points = r.vec<geo::LocalXY>();
    }
    g.osm = std::move(o);
  }
  g.dem.minM = r.pod<double>();
  g.dem.maxM = r.pod<double>();
  g.dem.nodataCells = r.pod<std::uint64_t>();
  g.dem.outsideCells = r.pod<std::uint64_t>();
  g.dem.implausibleCells = r.pod<std::uint64_t>();
  g.dem.sources.resize(r.count(8));
  for (auto& s : g.dem.sources)
    s = r.str();
  const auto n = r.count(8);
  for (std::size_t i = 0; i < n; ++i) {
    std::string name = r.str();
    g.custom.emplace(std::move(name), r.grid<float>());
  }
  return g;
}

std::vector<char> encode(const Classification& c) {
  Writer w;
  w.pod(c.haze);
  w.grid(c.corrected);
  w.grid(c.classMap);
  putGrids(w, c.weights.perClass);
  w.grid(c.weights.coverage);
  w.vec(c.fractions);
  w.pod(std::uint64_t(c.speckleRemoved));
  const classify::Accuracy& a = c.accuracy;
  w.str(a.method);
  w.pod(std::int64_t(a.folds));
  w.pod(a.blockM);
  w.pod(std::int64_t(a.classCount));
  w.vec(a.confusion);
  w.pod(a.samplesOutside);
  w.vec(c.trainingPerClass);
  w.pod(c.landcoverInterior);
  w.pod(std::uint8_t(c.fromTerrain));
  return std::move(w.buffer());
}

Classification decodeClassification(const std::vector<char>& bytes,
                                    const ClassifyOptions& options) {
  Reader r(bytes);
  Classification c;
  c.classes = options.classes;
  c.haze = r.pod<classify::HazeCorrection>();
  c.corrected = r.grid<geo::Rgb8>();
  c.classMap = r.grid<std::uint8_t>();
  c.weights.perClass = getGrids<float>(r);
  c.weights.coverage = r.grid<float>();
  c.fractions = r.vec<double>();
  c.speckleRemoved = r.pod<std::uint64_t>();
  classify::Accuracy& a = c.accuracy;
  a.method = r.str();
  a.folds = int(r.pod<std::int64_t>());
  a.blockM = r.pod<double>();
  const auto n = r.pod<std::int64_t>();
  a.confusion = r.vec<std::int64_t>();
  if (n < 0 || n > classify::kMaxClasses || a.confusion.size() != std::size_t(n) * std::size_t(n) ||
      (n > 0 && std::size_t(n) != c.classes.classes.size()))
    throw std::runtime_error("cache: the accuracy's confusion matrix does not match the classes");
  a.classCount = int(n);
  a.samplesOutside = r.pod<std::int64_t>();
  c.trainingPerClass = r.vec<std::uint64_t>();
  c.landcoverInterior = r.pod<std::uint64_t>();
  c.fromTerrain = r.pod<std::uint8_t>() != 0;
  return c;
}

std::vector<char> encode(const SkyView& s) {
  Writer w;
  w.grid(s.open);
  return std::move(w.buffer());
}

SkyView decodeSkyView(const std::vector<char>& bytes) {
  Reader r(bytes);
  SkyView s;
  s.open = r.grid<std::uint8_t>();
  return s;
}

std::vector<char> encode(const classify::Coast& c) {
  Writer w;
  w.grid(c.sea);
  w.grid(c.distanceToShoreM);
  w.grid(c.classInfluence);
  w.pod(std::uint64_t(c.land.size()));
  for (const auto& p : c.land) {
    putRing(w, p.outer);
    w.pod(std::uint64_t(p.holes.size()));
    for (const auto& h : p.holes)
      putRing(w, h);
  }
  w.pod(c.coastLengthM);
  w.pod(c.landAreaM2);
  w.pod(c.seaFraction);
  w.pod(std::uint64_t(c.rings));
  w.grid(c.lakeIds);
  w.pod(std::uint64_t(c.lakes.size()));
  for (const auto& l : c.lakes) {
    w.pod(l.levelM);
    w.pod(l.areaM2);
    w.pod(std::uint64_t(l.water.size()));
    for (const auto& p : l.water) {
      putRing(w, p.outer);
      w.pod(std::uint64_t(p.holes.size()));
      for (const auto& h : p.holes)
        putRing(w, h);
    }
  }
  w.grid(c.water);
  return std::move(w.buffer());
}

classify::Coast decodeCoast(const std::vector<char>& bytes) {
  Reader r(bytes);
  classify::Coast c;
  c.sea = r.grid<std::uint8_t>();
  c.distanceToShoreM = r.grid<float>();
  c.classInfluence = r.grid<float>();
  c.land.resize(r.count(8));
  for (auto& p : c.land) {
    p.outer = getRing(r);
    p.holes.resize(r.count(8));
    for (auto& h : p.holes)
      h = getRing(r);
  }
  c.coastLengthM = r.pod<double>();
  c.landAreaM2 = r.pod<double>();
  c.seaFraction = r.pod<double>();
  c.rings = r.pod<std::uint64_t>();
  c.lakeIds = r.grid<std::uint16_t>();
  c.lakes.resize(r.count(16));
  for (auto& l : c.lakes) {
    l.levelM = r.pod<double>();
    l.areaM2 = r.pod<double>();
    l.water.resize(r.count(8));
    for (auto& p : l.water) {
      p.outer = getRing(r);
      p.holes.resize(r.count(8));
      for (auto& h : p.holes)
        h = getRing(r);
    }
  }
  c.water = r.grid<std::uint8_t>();
  return c;
}

std::vector<char> encode(const Scattering& s) {
  Writer w;
  // Sized once: on an island this is hundreds of MB, and a growing buffer
  // would hold twice that at its last doubling.
  w.buffer().reserve(1024 + s.grass.species.size() * sizeof(int) + s.grass.perRegion.size() * 8 +
                     s.grass.total() * sizeof(scatter::GrassInstance) +
                     (s.plants.size() + s.collisionOnly.size()) * sizeof(scatter::Plant));
  w.pod(s.grass.regions);
  w.pod(std::uint64_t(s.grass.candidates));
  w.vec(s.grass.species);
  w.pod(std::uint64_t(s.grass.perRegion.size()));
  for (const auto& r : s.grass.perRegion)
    w.vec(r);
  w.vec(s.plants);
  w.vec(s.collisionOnly);
  w.pod(s.collisionStats);
  w.pod(s.survivalStats);
  w.vec(s.expectedPerSpecies);
  w.vec(s.placedPerSpecies);
  w.pod(s.osmTrees);
  w.vec(s.crops.perClass);
  w.pod(s.crops.cleared);
  w.pod(s.gridSeconds);
  w.pod(s.collisionSeconds);
  w.pod(s.survivalSeconds);
  return std::move(w.buffer());
}

Scattering decodeScattering(const std::vector<char>& bytes) {
  Reader r(bytes);
  Scattering s;
  s.grass.regions = r.pod<scatter::RegionGrid>();
  s.grass.candidates = r.pod<std::uint64_t>();
  s.grass.species = r.vec<int>();
  s.grass.perRegion.resize(r.count(8));
  for (auto& g : s.grass.perRegion)
    g = r.vec<scatter::GrassInstance>();
  s.plants = r.vec<scatter::Plant>();
  s.collisionOnly = r.vec<scatter::Plant>();
  s.collisionStats = r.pod<scatter::CollisionStats>();
  s.survivalStats = r.pod<scatter::SurvivalStats>();
  s.expectedPerSpecies = r.vec<std::size_t>();
  s.placedPerSpecies = r.vec<std::size_t>();
  s.osmTrees = r.pod<OsmTreeStats>();
  s.crops.perClass = r.vec<scatter::CropRowStats>();
  s.crops.cleared = r.pod<std::uint64_t>();
  s.gridSeconds = r.pod<double>();
  s.collisionSeconds = r.pod<double>();
  s.survivalSeconds = r.pod<double>();
  return s;
}

std::vector<char> encode(const Meshing& m) {
  Writer w;
  const auto& t = m.mesh;
  w.pod(t.cols);
  w.pod(t.rows);
  w.vec(t.boundsM);
  w.pod(t.tileM);
  w.pod(t.maxErrorM);
  w.pod(t.rmsErrorM);
  w.pod(m.seconds);
  w.pod(std::uint64_t(t.tiles.size()));
  for (const auto& tile : t.tiles) {
    w.pod(tile.col);
    w.pod(tile.row);
    w.pod(tile.x0), w.pod(tile.y0), w.pod(tile.x1), w.pod(tile.y1);
    w.pod(std::uint64_t(tile.lods.size()));
    for (const auto& l : tile.lods) {
      w.pod(l.errorBoundM);
      w.vec(l.positions);
      w.vec(l.normals);
      w.vec(l.uvs);
      w.vec(l.indices);
    }
  }
  return std::move(w.buffer());
}

Meshing decodeMeshing(const std::vector<char>& bytes) {
  Reader r(bytes);
  Meshing m;
  auto& t = m.mesh;
  t.cols = r.pod<int>();
  t.rows = r.pod<int>();
  t.boundsM = r.vec<double>();
  t.tileM = r.pod<double>();
  t.maxErrorM = r.pod<double>();
  t.rmsErrorM = r.pod<double>();
  m.seconds = r.pod<double>();
  t.tiles.resize(r.count(8));
  for (auto& tile : t.tiles) {
    tile.col = r.pod<int>();
    tile.row = r.pod<int>();
    tile.x0 = r.pod<double>(), tile.y0 = r.pod<double>(), tile.x1 = r.pod<double>(),
    tile.y1 = r.pod<double>();
    tile.lods.resize(r.count(8));
    for (auto& l : tile.lods) {
      l.errorBoundM = r.pod<double>();
      l.positions = r.vec<std::array<float, 3>>();
      l.normals = r.vec<std::array<float, 3>>();
      l.uvs = r.vec<std::array<float, 2>>();
      l.indices = r.vec<std::uint32_t>();
    }
  }
  return m;
}

std::vector<char> encode(const Texturing& t) {
  Writer w;
  w.pod(std::uint64_t(t.textures.size()));
  for (const auto& x : t.textures) {
    w.str(x.name);
    w.pod(x.width);
    w.pod(x.height);
    w.vec(x.pixels);
    w.pod(x.meanSrgb);
    w.pod(x.mipLevels);
  }
  const auto& s = t.splat;
  w.pod(s.grid);
  w.pod(s.textureCount);
  w.pod(std::uint64_t(s.maps.size()));
  for (const auto& m : s.maps)
    w.vec(m);
  w.grid(s.colourMap);
  w.vec(s.coverage);
  std::vector<std::uint8_t> zero(s.everywhereZero.begin(), s.everywhereZero.end());
  w.vec(zero);
  w.pod(s.uncoveredFraction);
  w.pod(std::uint8_t(t.delit ? 1 : 0));
  if (t.delit) {
    const auto& d = *t.delit;
    w.pod(d.sunAzimuthDeg);
    w.pod(d.sunElevationDeg);
    w.pod(d.imageHillshadeR);
    w.pod(d.albedoHillshadeR);
    w.pod(d.albedoHillshadeRWithinClass);
    w.grid(d.albedo);
  }
  return std::move(w.buffer());
}

Texturing decodeTexturing(const std::vector<char>& bytes) {
  Reader r(bytes);
  Texturing t;
  t.textures.resize(r.count(8));
  for (auto& x : t.textures) {
    x.name = r.str();
    x.width = r.pod<int>();
    x.height = r.pod<int>();
    x.pixels = r.vec<geo::Rgb8>();
    x.meanSrgb = r.pod<std::array<double, 3>>();
    x.mipLevels = r.pod<int>();
  }
  auto& s = t.splat;
  s.grid = r.pod<geo::GridSpec>();
  s.textureCount = r.pod<int>();
  s.maps.resize(r.count(8));
  for (auto& m : s.maps)
    m = r.vec<std::uint8_t>();
  s.colourMap = r.grid<geo::Rgb8>();
  s.coverage = r.vec<double>();
  const auto zero = r.vec<std::uint8_t>();
  s.everywhereZero.assign(zero.begin(), zero.end());
  s.uncoveredFraction = r.pod<double>();
  if (r.pod<std::uint8_t>()) {
    Texturing::DeLit d;
    d.sunAzimuthDeg = r.pod<double>();
    d.sunElevationDeg = r.pod<double>();
    d.imageHillshadeR = r.pod<double>();
    d.albedoHillshadeR = r.pod<double>();
    d.albedoHillshadeRWithinClass = r.pod<double>();
    d.albedo = r.grid<geo::Rgb8>();
    t.delit = std::move(d);
  }
  return t;
}

} // namespace macchia::cache
