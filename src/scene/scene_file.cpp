#include "geo/error.hpp"
#include "geo/noise.hpp"
#include "models/plant_models.hpp"
#include "scene/preset.hpp"
#include "scene/scene.hpp"
#include "scene/scene_table.hpp"
#include "scene/weights_reader.hpp"

#include <algorithm>

namespace macchia {

namespace {

using scene::TomlTable;

geo::Resampling readResampling(TomlTable& t) {
  const std::string r = t.choice("resampling", {"nearest", "bilinear", "cubic"}, "bilinear");
  if (r == "nearest") return geo::Resampling::Nearest;
  if (r == "cubic") return geo::Resampling::Cubic;
  return geo::Resampling::Bilinear;
}

geo::LonLatBox readLonLatBox(TomlTable& t, std::string_view key) {
  auto v = t.optNumbers(key, 4);
  geo::LonLatBox b{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
  if (!(b.west >= -180 && b.east <= 180 && b.south >= -90 && b.north <= 90))
    t.fail(key, "expected [west, south, east, north] in degrees within -180..180 / -90..90");
  if (!b.valid())
    t.fail(key, "expected [west, south, east, north] with west < east and south < north");
  return b;
}

// An ISO 8601 moment with its zone (geo::parseIsoTime), the error at its key.
geo::UtcTime readMoment(const TomlTable& t, std::string_view key, const std::string& text) {
  try {
    return geo::parseIsoTime(text, std::string(key));
  } catch (const InputError&) {
    t.fail(key, "expected an ISO 8601 date and time with its zone, e.g. "
                "\"2020-06-05T08:12:00Z\" or \"2020-06-05T10:12+02:00\" (got \"" +
                    text.substr(0, 64) + "\")");
  }
}

RasterInput readRaster(TomlTable& t, const Scene& s, const std::string& what, int bandCount) {
  RasterInput in;
  std::optional<std::vector<std::string>> paths = t.optStrings("paths");
  if (auto p = t.optString("path")) {
    if (paths) t.fail("path", "give either path or paths, not both");
    paths = std::vector<std::string>{*p};
  }
  if (!paths) throw InputError(t.whereTable() + ": missing key 'path' (a raster file) or 'paths'");
  for (const auto& p : *paths) {
    in.pathsAsWritten.push_back(p);
    const std::filesystem::path fp(p);
    in.paths.push_back(fp.is_absolute() ? fp : s.dir / fp);
  }
  in.options.what = s.file.filename().string() + " " + what;
  in.options.crs = t.optString("crs");
  in.options.assignCrs = t.optString("assign_crs");
  if (in.options.crs && in.options.assignCrs)
    t.fail("assign_crs",
           "give crs (a file with none) or assign_crs (replacing the file's), not both");
  if (t.has("bounds_lonlat")) in.options.boundsLonLat = readLonLatBox(t, "bounds_lonlat");
  in.options.nodata = t.optNumber("nodata");
  if (auto b = t.optNumbers("bands", std::size_t(bandCount))) {
    for (double v : *b) {
      if (v < 1 || v != double(int(v))) t.fail("bands", "expected 1-based band numbers");
      in.bands.push_back(int(v));
    }
  } else {
    for (int i = 1; i <= bandCount; ++i)
      in.bands.push_back(i);
  }
  in.resampling = readResampling(t);
  return in;
}

SyntheticInput readSynthetic(TomlTable& t) {
  SyntheticInput s;
  s.originLat = t.number("origin_lat");
  t.requireRange("origin_lat", s.originLat, -80, 84);
  s.originLon = t.number("origin_lon");
  t.requireRange("origin_lon", s.originLon, -180, 180);
  const auto w = t.integer("width", 512), h = t.integer("height", 512);
  if (w < 8 || h < 8) t.fail(w < 8 ? "width" : "height", "expected at least 8 cells");
  if (w > 1'000'000 || h > 1'000'000)
    t.fail(w > 1'000'000 ? "width" : "height", "expected at most 1000000 cells");
  s.width = int(w);
  s.height = int(h);
  s.cellM = t.number("cell_m", 10.0);
  t.requireRange("cell_m", s.cellM, 0.01, 100000.0);
  auto& p = s.params;
  p.fbm.scaleM = t.number("scale_m", 0.4 * std::max(w, h) * s.cellM);
  t.requirePositive("scale_m", p.fbm.scaleM);
  p.fbm.octaves = int(t.integer("octaves", 7));
  if (p.fbm.octaves < 1 || p.fbm.octaves > 16) t.fail("octaves", "expected 1..16");
  p.fbm.persistence = t.number("persistence", 0.5);
  t.requireRange("persistence", p.fbm.persistence, 0.0, 1.0);
  p.fbm.lacunarity = t.number("lacunarity", 2.0);
  t.requireRange("lacunarity", p.fbm.lacunarity, 1.0, 4.0);
  p.minM = t.number("min_m", -30.0);
  t.requireRange("min_m", p.minM, -12000.0, 12000.0);
  p.maxM = t.number("max_m", 400.0);
  t.requireRange("max_m", p.maxM, -12000.0, 12000.0);
  if (!(p.maxM > p.minM)) t.fail("max_m", "expected max_m > min_m");
  p.islandFalloff = t.number("island_falloff", 0.0);
  t.requireRange("island_falloff", p.islandFalloff, 0.0, 1.0);
  t.finish();
  return s;
}

classify::Range readRange(TomlTable& t, std::string_view key, double lo, double hi, bool hue,
                          classify::Range fallback) {
  auto v = t.optNumbers(key, 2);
  if (!v) return fallback;
  const classify::Range r{(*v)[0], (*v)[1]};
  const std::string unit = hue ? "degrees 0..360" : "0..1";
  if (r.lo < lo || r.lo > hi || r.hi < lo || r.hi > hi)
    t.fail(key, "expected [low, high] in " + unit + ", got [" + std::to_string(r.lo) + ", " +
                    std::to_string(r.hi) + "]");
  if (r.lo == r.hi) t.fail(key, "empty range: low equals high");
  if (!hue && r.lo > r.hi)
    t.fail(key, "inverted range: expected low < high (only hue may wrap through 0)");
  return r;
}

classify::HsvBox readBox(TomlTable& t) {
  classify::HsvBox b;
  b.hue = readRange(t, "hue", 0, 360, true, b.hue);
  b.sat = readRange(t, "sat", 0, 1, false, b.sat);
  b.val = readRange(t, "val", 0, 1, false, b.val);
  return b;
}

std::array<std::uint8_t, 3> readColour(TomlTable& t, std::string_view key,
                                       std::array<std::uint8_t, 3> fallback) {
  auto v = t.optNumbers(key, 3);
  if (!v) return fallback;
  std::array<std::uint8_t, 3> c{};
  for (int i = 0; i < 3; ++i) {
    if ((*v)[i] < 0 || (*v)[i] > 255) t.fail(key, "expected [r, g, b] in 0..255");
    c[i] = std::uint8_t((*v)[i]);
  }
  return c;
}

void readClasses(TomlTable& top, Scene& s) {
  auto tables = top.tables("classes");
  if (int(tables.size()) > classify::kMaxClasses)
    top.fail("classes", "at most " + std::to_string(classify::kMaxClasses) + " classes");
  for (TomlTable& t : tables) {
    classify::ClassDef c;
    c.name = t.string("name");
    for (const auto& other : s.classify.classes.classes)
      if (other.name == c.name) t.fail("name", "class \"" + c.name + "\" is defined twice");
    const std::string cover = t.choice("cover", classify::coverNames(), "");
    if (cover.empty())
      throw InputError(t.whereTable() + ": missing key 'cover' (one of the cover types)");
    c.cover = *classify::coverFromName(cover);
    c.colour = readColour(t, "colour", classify::defaultCoverColour(c.cover));
    const bool direct = t.has("hue") || t.has("sat") || t.has("val");
    if (direct) c.boxes.push_back(readBox(t));
    c.ownBox = direct;
    for (TomlTable& r : t.tables("ranges")) {
      c.boxes.push_back(readBox(r));
      r.finish();
    }
    t.finish();
    s.classify.classes.classes.push_back(std::move(c));
  }
}

void readForest(TomlTable& t, classify::ForestSettings& f) {
  auto integer = [&t](const char* key, int& v, int lo, int hi) {
    const std::int64_t x = t.integer(key, v);
    if (x < lo || x > hi)
      t.fail(key, "expected an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    v = int(x);
  };
  integer("trees", f.trees, 1, 1000);
  integer("max_depth", f.maxDepth, 1, 40);
  integer("min_samples", f.minSamples, 1, 1000);
  integer("window_px", f.windowPx, 3, 15);
  if (f.windowPx % 2 == 0) t.fail("window_px", "expected an odd number of pixels");
  integer("folds", f.folds, 2, 20);
  f.blockM = t.number("block_m", f.blockM);
  t.requireRange("block_m", f.blockM, 30.0, 100000.0);
  t.finish();
}

// The index of the scene's class `name`; -1 when it has none.
int classNamed(const std::vector<classify::ClassDef>& classes, const std::string& name) {
  for (std::size_t k = 0; k < classes.size(); ++k)
    if (classes[k].name == name) return int(k);
  return -1;
}

// A built-in table's class (land-cover codes, OSM tags): the scene's class of
// that name, else its first of that cover; -1 with neither.
int classOrCover(const std::vector<classify::ClassDef>& classes, const std::string& name,
                 const std::string& coverName) {
  if (const int k = classNamed(classes, name); k >= 0) return k;
  const auto cover = classify::coverFromName(coverName);
  for (std::size_t k = 0; cover && k < classes.size(); ++k)
    if (classes[k].cover == *cover) return int(k);
  return -1;
}

// [landcover]: the map and its codes, each to a class of the scene's.
void readLandcover(TomlTable& t, Scene& s) {
  s.georeference.landcover = readRaster(t, s, "landcover", 1);
  LandcoverSettings lc;
  const auto& classes = s.classify.classes.classes;
  if (auto own = t.isTable("codes") ? t.optTable("codes") : std::nullopt) {
    // The scene's own table: code = "class name".
    lc.codes = "table";
    for (const std::string& key : own->keys()) {
      char* end = nullptr;
      const double code = std::strtod(key.c_str(), &end);
      if (key.empty() || *end || !std::isfinite(code))
        own->fail(key, "expected a numeric code as the key (e.g. 323 = \"maquis\")");
      const std::string name = own->string(key);
      const int k = classNamed(classes, name);
      if (k < 0) own->fail(key, "no class is named \"" + name + "\"");
      lc.classOf.push_back({code, k});
    }
    own->finish();
  } else {
    lc.codes = t.choice("codes", {"corine", "corine-index", "worldcover"}, "corine");
    const toml::table tables = scene::landcoverCodeTables();
    const std::string family = lc.codes == "worldcover" ? "worldcover" : "corine";
    const toml::table& table = *tables[family].as_table();
    // A code's class: the scene's class of that name, else its first of that
    // cover; none: the code is no data (the sea comes from the DEM anyway).
    auto classOfCode = [&](double code) -> int {
      char key[32];
      std::snprintf(key, sizeof key, "%.0f", code);
      const toml::array* entry = table[key].as_array();
      if (!entry || entry->size() != 2) return -1;
      return classOrCover(classes, entry->get(0)->value_or(std::string()),
                          entry->get(1)->value_or(std::string()));
    };
    if (lc.codes == "corine-index") {
      const toml::array& codes = *tables["corine-index"]["codes"].as_array();
      for (std::size_t i = 0; i < codes.size(); ++i)
        if (const int k = classOfCode(codes.get(i)->value_or(0.0)); k >= 0)
          lc.classOf.push_back({double(i + 1), k});
    } else {
      for (const auto& [key, v] : table) {
        const double code = std::strtod(std::string(key.str()).c_str(), nullptr);
        if (const int k = classOfCode(code); k >= 0) lc.classOf.push_back({code, k});
      }
    }
  }
  std::sort(lc.classOf.begin(), lc.classOf.end());
  if (lc.classOf.empty())
    t.fail("codes", "no code of the table maps to a class of the scene's [[classes]]");
  s.classify.landcover = std::move(lc);
  t.finish();
}

// [classify.terrain]: each rule's class by name; a preset's class the scene
// replaced is its first class of that cover.
void readTerrainRules(TomlTable& t, Scene& s) {
  classify::TerrainClassRules r;
  const auto& classes = s.classify.classes.classes;
  auto classOf = [&](const char* key) {
    const std::string name = t.string(key);
    if (const int k = classNamed(classes, name); k >= 0) return k;
    // A preset's class the scene replaced: its first of that cover, or none.
    if (scene::isPresetSource(t.sourceOf(key)))
      return classOrCover(classes, name, scene::presetClassCover(s.preset, name));
    t.fail(key, "no class is named \"" + name + "\"");
  };
  r.flat = classOf("flat");
  r.gentle = classOf("gentle");
  r.steep = classOf("steep");
  r.cliff = classOf("cliff");
  r.high = classOf("high");
  r.summit = classOf("summit");
  auto deg = [&](const char* key, double& v) {
    v = t.number(key, v);
    t.requireRange(key, v, 0.0, 90.0);
  };
  deg("gentle_deg", r.gentleDeg);
  deg("steep_deg", r.steepDeg);
  deg("cliff_deg", r.cliffDeg);
  deg("shaded_woodland_deg", r.shadedWoodlandDeg);
  if (!(r.gentleDeg <= r.steepDeg && r.steepDeg <= r.cliffDeg))
    t.fail("steep_deg", "expected gentle_deg <= steep_deg <= cliff_deg");
  auto height = [&](const char* key, double& v) {
    v = t.number(key, v);
    t.requireRange(key, v, -500.0, 9000.0);
  };
  height("woodland_above_m", r.woodlandAboveM);
  height("treeline_m", r.treelineM);
  height("bare_above_m", r.bareAboveM);
  if (r.treelineM > r.bareAboveM) t.fail("treeline_m", "expected treeline_m <= bare_above_m");
  s.classify.terrain = r;
  t.finish();
}

// The classification a scene gets unless it says: its land-cover map's, else
// (with no image) its extract's land use, else the HSV rules.
std::string defaultMethod(const Scene& s) {
  if (s.classify.landcover) return "landcover";
  if (s.classify.osm && !s.georeference.image) return "osm";
  return "hsv";
}

// [osm]: the extract, and its area tags to the scene's classes.
void readOsm(TomlTable& t, Scene& s) {
  OsmInput in;
  in.pathAsWritten = t.string("path");
  const std::filesystem::path fp(in.pathAsWritten);
  in.path = fp.is_absolute() ? fp : s.dir / fp;
  s.georeference.osm = std::move(in);
  OsmClassSettings o;
  o.overrideImage = t.boolean("override", false);
  o.buildings = t.boolean("buildings", true);
  o.roads = t.boolean("roads", true);
  const auto& classes = s.classify.classes.classes;
  if (auto own = t.isTable("classes") ? t.optTable("classes") : std::nullopt) {
    for (const std::string& key : own->keys()) {
      const std::string name = own->string(key);
      const int k = classNamed(classes, name);
      if (k < 0) own->fail(key, "no class is named \"" + name + "\"");
      o.classOfTag.push_back({key, k});
    }
    own->finish();
  } else {
    // The built-in table: a class of that name, else the scene's first of that cover.
    const toml::table table = scene::osmLanduseTable();
    for (const auto& [key, v] : *table["tags"].as_table()) {
      const toml::array* entry = v.as_array();
      if (!entry || entry->size() != 2) continue;
      const int k = classOrCover(classes, entry->get(0)->value_or(std::string()),
                                 entry->get(1)->value_or(std::string()));
      if (k >= 0) o.classOfTag.push_back({std::string(key.str()), k});
    }
  }
  std::sort(o.classOfTag.begin(), o.classOfTag.end());
  s.classify.osm = std::move(o);
  t.finish();
}

void readClassifySettings(TomlTable& t, Scene& s) {
  auto& c = s.classify;
  // A scene with a land-cover map uses it unless it says otherwise; one with
  // an OpenStreetMap extract and no image, its land use.
  const std::string method =
      t.choice("method", {"hsv", "trained", "landcover", "osm"}, defaultMethod(s));
  c.method = method == "trained"     ? ClassifyMethod::Trained
             : method == "landcover" ? ClassifyMethod::Landcover
             : method == "osm"       ? ClassifyMethod::Osm
                                     : ClassifyMethod::Hsv;
  const std::string from = t.choice("training_from", {"labels", "landcover", "osm"}, "labels");
  c.trainingFrom = from == "landcover" ? TrainingFrom::Landcover
                   : from == "osm"     ? TrainingFrom::Osm
                                       : TrainingFrom::Labels;
  if (c.method == ClassifyMethod::Osm && !c.osm)
    t.fail("method", "method = \"osm\" needs an [osm] extract (path)");
  if (c.trainingFrom == TrainingFrom::Osm && !c.osm)
    t.fail("training_from", "training_from = \"osm\" needs an [osm] extract (path)");
  if (auto p = t.optString("training")) {
    const std::filesystem::path fp(*p);
    c.training = fp.is_absolute() ? fp : s.dir / fp;
    c.trainingAsWritten = *p;
  }
  if (c.method == ClassifyMethod::Landcover && !c.landcover)
    t.fail("method", "method = \"landcover\" needs a [landcover] map (path, codes)");
  if (c.trainingFrom == TrainingFrom::Landcover && !c.landcover)
    t.fail("training_from", "training_from = \"landcover\" needs a [landcover] map (path, codes)");
  if (c.method == ClassifyMethod::Trained && !c.training && c.trainingFrom == TrainingFrom::Labels)
    t.fail("method", "method = \"trained\" needs classify.training (a GeoJSON or GeoPackage of "
                     "points or polygons with a 'class' property) or training_from = "
                     "\"landcover\"");
  if (auto f = t.optTable("forest")) readForest(*f, c.forest);
  if (auto f = t.optTable("terrain")) readTerrainRules(*f, s);
  if (auto f = t.optString("fallback")) {
    int idx = -1;
    for (std::size_t i = 0; i < c.classes.classes.size(); ++i)
      if (c.classes.classes[i].name == *f) idx = int(i);
    // A preset's fallback the scene's own classes lack: the default (the last).
    if (idx < 0 && !scene::isPresetSource(t.sourceOf("fallback")))
      t.fail("fallback", "no class is named \"" + *f + "\"");
    if (idx >= 0) c.classes.fallback = idx;
  }
  c.minAreaPx = int(t.integer("min_area_px", c.minAreaPx));
  if (c.minAreaPx < 0) t.fail("min_area_px", "expected an integer >= 0");
  c.smoothingM = t.number("smoothing_m", c.smoothingM);
  if (c.smoothingM < 0) t.fail("smoothing_m", "expected a number >= 0");
  if (auto h = t.optTable("haze")) {
    auto& z = c.haze;
    z.enabled = h->boolean("enabled", z.enabled);
    z.darkPercentile = h->number("percentile", z.darkPercentile);
    h->requireRange("percentile", z.darkPercentile, 0.0, 50.0);
    z.scatteringExponent = h->number("scattering_exponent", z.scatteringExponent);
    h->requireRange("scattering_exponent", z.scatteringExponent, 0.0, 6.0);
    if (auto w = h->optNumbers("wavelengths_nm", 3)) {
      for (int i = 0; i < 3; ++i) {
        if (!((*w)[i] > 100 && (*w)[i] < 3000))
          h->fail("wavelengths_nm", "expected wavelengths in nm (100..3000)");
        z.wavelengthsNm[i] = (*w)[i];
      }
    }
    z.strength = h->number("strength", z.strength);
    h->requireRange("strength", z.strength, 0.0, 1.0);
    h->finish();
  }
  t.finish();
}

void readSea(TomlTable& t, Scene& s) {
  auto& z = s.sea;
  z.seaLevelM = t.number("sea_level_m", z.seaLevelM);
  t.requireRange("sea_level_m", z.seaLevelM, -500.0, 9000.0);
  z.coastHeightM = t.number("coast_height_m", z.coastHeightM);
  t.requireRange("coast_height_m", z.coastHeightM, -500.0, 9000.0);
  if (z.coastHeightM < z.seaLevelM)
    t.fail("coast_height_m", "expected coast_height_m >= sea_level_m");
  z.coastBlendM = t.number("coast_blend_m", z.coastBlendM);
  if (z.coastBlendM < 0) t.fail("coast_blend_m", "expected a number >= 0");
  z.minAreaM2 = t.number("min_area_m2", z.minAreaM2);
  if (z.minAreaM2 < 0) t.fail("min_area_m2", "expected a number >= 0");
  z.minImageShare = t.number("min_image_share", z.minImageShare);
  t.requireRange("min_image_share", z.minImageShare, 0.0, 1.0);
  z.waterShare = t.number("water_share", z.waterShare);
  t.requireRange("water_share", z.waterShare, 0.0, 1.0);
  s.dem.fuseImage = t.boolean("fuse_image", s.dem.fuseImage);
  s.dem.seaFromOsm = t.choice("from", {"dem", "osm"}, "dem") == "osm";
  if (s.dem.seaFromOsm && !s.georeference.osm)
    t.fail("from", "from = \"osm\" needs an [osm] extract (path) with natural=coastline ways");
  if (auto p = t.optString("reference_shoreline")) {
    const std::filesystem::path fp(*p);
    s.referenceShoreline = fp.is_absolute() ? fp : s.dir / fp;
    s.referenceShorelineAsWritten = *p;
  }
  t.finish();
}

void readWater(TomlTable& t, Scene& s) {
  auto& d = s.dem;
  d.lakes = t.boolean("lakes", d.lakes);
  d.lakeMinAreaM2 = t.number("lake_min_area_m2", d.lakeMinAreaM2);
  t.requireRange("lake_min_area_m2", d.lakeMinAreaM2, 0.0, 1e12);
  d.imageLakes = t.boolean("image_lakes", d.imageLakes);
  d.imageLakeMinAreaM2 = t.number("image_lake_min_area_m2", d.imageLakeMinAreaM2);
  t.requireRange("image_lake_min_area_m2", d.imageLakeMinAreaM2, 0.0, 1e12);
  t.finish();
}

void readRasters(TomlTable& top, Scene& s) {
  for (TomlTable& t : top.tables("rasters")) {
    CustomRaster r;
    r.name = t.string("name");
    for (const auto& o : s.georeference.rasters)
      if (o.name == r.name) t.fail("name", "raster \"" + r.name + "\" is defined twice");
    r.input = readRaster(t, s, "rasters." + r.name, 1);
    t.finish();
    s.georeference.rasters.push_back(std::move(r));
  }
}

void readTexturing(TomlTable& top, Scene& s) {
  auto& tx = s.texturing;
  std::optional<std::string> fallbackName;
  std::string fallbackWhere;
  bool fallbackFromPreset = false;
  if (auto t = top.optTable("texturing")) {
    if (auto c = t->optNumber("cell_m")) {
      t->requireRange("cell_m", *c, 0.01, 100000.0);
      tx.cellM = *c;
    }
    tx.textureSize = int(t->integer("texture_size", tx.textureSize));
    if (tx.textureSize < 16 || tx.textureSize > 4096 || (tx.textureSize & (tx.textureSize - 1)))
      t->fail("texture_size", "expected a power of two in 16..4096");
    tx.imageBlend = t->number("image_blend", tx.imageBlend);
    t->requireRange("image_blend", tx.imageBlend, 0.0, 1.0);
    tx.delight = t->boolean("delight", tx.delight);
    tx.detailTint = t->number("detail_tint", tx.detailTint);
    t->requireRange("detail_tint", tx.detailTint, 0.0, 1.0);
    fallbackName = t->optString("fallback");
    fallbackWhere = t->where("fallback");
    fallbackFromPreset = scene::isPresetSource(t->sourceOf("fallback"));
    t->finish();
  }
  for (TomlTable& t : top.tables("textures")) {
    TextureDef d;
    d.name = t.string("name");
    for (const auto& o : tx.textures)
      if (o.name == d.name) t.fail("name", "texture \"" + d.name + "\" is defined twice");
    const auto proc = t.optString("procedural");
    const auto path = t.optString("path");
    if (proc && path) t.fail("path", "give either procedural or path, not both");
    if (!proc && !path)
      throw InputError(t.whereTable() + ": a texture needs procedural = \"...\" (one of " + [] {
        std::string l;
        for (const auto& n : texturing::proceduralNames())
          l += (l.empty() ? "" : ", ") + n;
        return l;
      }() + ") or path = \"image.png\"");
    if (proc) {
      if (!texturing::proceduralFromName(*proc, d.kind)) {
        std::string l;
        for (const auto& n : texturing::proceduralNames())
          l += (l.empty() ? "" : ", ") + ("\"" + n + "\"");
        t.fail("procedural", "expected one of " + l + ", got \"" + *proc + "\"");
      }
    } else {
      d.procedural = false;
      d.pathAsWritten = *path;
      const std::filesystem::path p(*path);
      d.path = p.is_absolute() ? p : s.dir / p;
      if (!std::filesystem::exists(d.path))
        t.fail("path", "texture file not found: " + d.path.string());
    }
    d.tileM = t.number("tile_m", d.tileM);
    t.requirePositive("tile_m", d.tileM);
    if (auto tint = t.optNumbers("tint", 3)) {
      for (int i = 0; i < 3; ++i) {
        if (!((*tint)[i] >= 0 && (*tint)[i] <= 4))
          t.fail("tint", "expected [r, g, b] factors in 0..4");
        d.tint[i] = (*tint)[i];
      }
    }
    d.weights = scene::readWeights(t, s, "texture:" + d.name);
    t.finish();
    tx.textures.push_back(std::move(d));
  }
  if (tx.textures.size() > std::size_t(kMaxTextures))
    top.fail("textures", "at most " + std::to_string(kMaxTextures) + " textures (" +
                             std::to_string(kMaxTextures / 4) + " splat maps)");
  if (fallbackName) {
    int idx = -1;
    for (std::size_t i = 0; i < tx.textures.size(); ++i)
      if (tx.textures[i].name == *fallbackName) idx = int(i);
    // A preset's fallback the scene's own textures lack: the default.
    if (idx < 0 && !fallbackFromPreset)
      throw InputError(fallbackWhere + ": no texture is named \"" + *fallbackName + "\"");
    if (idx >= 0) tx.fallback = idx;
  }
}

void readScatter(TomlTable& top, Scene& s) {
  auto& sc = s.scatter;
  if (auto t = top.optTable("scatter")) {
    sc.regionM = t->number("region_m", sc.regionM);
    t->requireRange("region_m", sc.regionM, 8.0, 1024.0);
    sc.grassCellM = t->number("grass_cell_m", sc.grassCellM);
    t->requireRange("grass_cell_m", sc.grassCellM, 0.05, 1000.0);
    sc.grassDensity = t->number("grass_density", sc.grassDensity);
    t->requireRange("grass_density", sc.grassDensity, 0.0, 100.0);
    sc.survival = t->choice("high_cover", {"survival", "collision"}, "survival") == "survival";
    sc.attemptsPerPlant = t->number("attempts_per_plant", sc.attemptsPerPlant);
    t->requireRange("attempts_per_plant", sc.attemptsPerPlant, 0.1, 1000.0);
    sc.survivalIterations = int(t->integer("survival_iterations", sc.survivalIterations));
    if (sc.survivalIterations < 0 || sc.survivalIterations > 10000)
      t->fail("survival_iterations", "expected 0..10000");
    sc.survivalStart = t->number("survival_start", sc.survivalStart);
    t->requireRange("survival_start", sc.survivalStart, 0.0, 1.0);
    sc.gardenShare = t->number("garden_share", sc.gardenShare);
    t->requireRange("garden_share", sc.gardenShare, 0.0, 1.0);
    if (auto m = t->optInteger("max_plants")) {
      if (*m < 1) t->fail("max_plants", "expected a positive integer");
      sc.maxPlants = std::size_t(*m);
    }
    s.output.plotWindowM = t->number("plot_window_m", s.output.plotWindowM);
    t->requireRange("plot_window_m", s.output.plotWindowM, 10.0, 100000.0);
    t->finish();
  }
  double maxRadius = 0;
  for (TomlTable& t : top.tables("species")) {
    SpeciesSpec sp;
    auto& d = sp.def;
    d.name = t.string("name");
    for (const auto& o : s.scatter.species)
      if (o.def.name == d.name) t.fail("name", "species \"" + d.name + "\" is defined twice");
    const std::string kind = t.choice("kind", {"grass", "shrub", "tree", "rock"}, "");
    if (kind.empty())
      throw InputError(t.whereTable() + ": missing key 'kind' (grass, shrub, tree or rock)");
    d.kind = kind == "grass"   ? scatter::SpeciesKind::Grass
             : kind == "shrub" ? scatter::SpeciesKind::Shrub
             : kind == "tree"  ? scatter::SpeciesKind::Tree
                               : scatter::SpeciesKind::Rock;
    if (auto h = t.optNumbers("height_m", 2)) {
      d.heightMinM = (*h)[0];
      d.heightMaxM = (*h)[1];
      if (!(d.heightMinM > 0 && d.heightMaxM >= d.heightMinM && d.heightMaxM <= 200))
        t.fail("height_m", "expected [min, max] heights with 0 < min <= max <= 200 m");
    }
    d.colour = readColour(t, "colour", {120, 140, 60});
    if (auto m = t.optString("model")) {
      models::Archetype a;
      if (!models::archetypeFromName(*m, a))
        t.fail("model", "expected one of \"pine\", \"oak\", \"olive\", \"arbutus\", \"shrub\", "
                        "\"rock\", got \"" +
                            *m + "\"");
      sp.model = *m;
    }
    sp.planted = t.boolean("planted", false);
    if (sp.planted && !d.highCover())
      t.fail("planted", "only shrubs and trees are planted in rows; grass is scattered");
    if (d.highCover()) {
      d.radiusM = t.number("radius_m");
      if (!(d.radiusM > 0 && d.radiusM <= 1000))
        t.fail("radius_m",
               "expected a collision radius in (0, 1000] m, got " + std::to_string(d.radiusM));
      if (auto cr = t.optNumbers("crown_radius_m", 2)) {
        d.crownMinM = (*cr)[0];
        d.crownMaxM = (*cr)[1];
        if (!(d.crownMinM > 0 && d.crownMaxM >= d.crownMinM && d.crownMaxM <= 100 &&
              d.crownMaxM >= d.radiusM))
          t.fail("crown_radius_m", "expected [min, max] full-grown crown radii with 0 < min <= "
                                   "max <= 100 m and max >= radius_m (" +
                                       std::to_string(d.radiusM) + " m)");
      }
      d.densityPerHa = t.number("density_per_ha", sp.planted ? 1.0 : 0.0);
      if (!(d.densityPerHa > 0 && d.densityPerHa <= 1e6))
        t.fail("density_per_ha", "expected a density in (0, 1000000] plants per hectare");
      d.seedRadiusM = t.number("seed_radius_m", 4.0 * d.radiusM);
      t.requirePositive("seed_radius_m", d.seedRadiusM);
      d.seedsPerIteration = int(t.integer("seeds_per_iteration", d.seedsPerIteration));
      if (d.seedsPerIteration < 0 || d.seedsPerIteration > 64)
        t.fail("seeds_per_iteration", "expected 0..64");
      d.maturityAge = int(t.integer("maturity_age", d.maturityAge));
      if (d.maturityAge < 0 || d.maturityAge > 250) t.fail("maturity_age", "expected 0..250");
      d.maxAge = int(t.integer("max_age", d.maxAge));
      if (d.maxAge < 1 || d.maxAge > 250) t.fail("max_age", "expected 1..250 iterations");
      d.growth = t.number("growth", d.growth);
      t.requireRange("growth", d.growth, 0.0, 1.0);
      maxRadius = std::max(maxRadius, d.radiusM);
    } else {
      for (const char* k : {"radius_m", "crown_radius_m", "density_per_ha", "seed_radius_m",
                            "seeds_per_iteration", "maturity_age", "max_age", "growth"})
        if (t.has(k))
          t.fail(k, "grass is scattered on the jittered grid: this key belongs to shrubs, trees "
                    "and rocks");
    }
    sp.weights = scene::readWeights(t, s, "species:" + d.name);
    t.finish();
    sc.species.push_back(std::move(sp));
  }
  if (sc.species.size() > 250) top.fail("species", "at most 250 species");
  const auto grassCount = std::count_if(sc.species.begin(), sc.species.end(),
                                        [](const SpeciesSpec& p) { return !p.def.highCover(); });
  if (grassCount > 16)
    top.fail("species", "at most 16 grass species (grass.bin holds 4 bits of species); got " +
                            std::to_string(grassCount));
  for (TomlTable& t : top.tables("crops")) {
    CropRowSpec c;
    c.className = t.string("class");
    c.classIndex = classNamed(s.classify.classes.classes, c.className);
    c.speciesName = t.string("species");
    // The preset's rows for a class or species the scene's own lists lack: none.
    const bool preset = scene::isPresetSource(t.sourceOf("class"));
    const bool hasSpecies =
        std::any_of(sc.species.begin(), sc.species.end(),
                    [&](const SpeciesSpec& p) { return p.def.name == c.speciesName; });
    c.rowM = t.number("row_m", c.rowM);
    t.requireRange("row_m", c.rowM, 0.5, 100.0);
    c.spacingM = t.number("spacing_m", c.spacingM);
    t.requireRange("spacing_m", c.spacingM, 0.3, 100.0);
    t.finish();
    if (preset && (c.classIndex < 0 || !hasSpecies)) continue;
    if (c.classIndex < 0) t.fail("class", "no class is named \"" + c.className + "\"");
    if (s.classify.classes.classes[std::size_t(c.classIndex)].cover != classify::Cover::Crops)
      t.fail("class", "class \"" + c.className + "\" is not of cover \"crops\"");
    for (std::size_t k = 0; k < sc.species.size(); ++k)
      if (sc.species[k].def.name == c.speciesName) c.species = int(k);
    if (c.species < 0) t.fail("species", "no species is named \"" + c.speciesName + "\"");
    if (!sc.species[std::size_t(c.species)].def.highCover())
      t.fail("species", "rows are of shrubs or trees, not grass");
    for (const CropRowSpec& o : sc.crops)
      if (o.classIndex == c.classIndex)
        t.fail("class", "class \"" + c.className + "\" has rows twice");
    sc.crops.push_back(std::move(c));
  }
  // Regions of one scatter pass must not reach each other (collision_scatter.hpp).
  if (sc.regionM < 8.0 * maxRadius)
    top.fail("scatter", "scatter.region_m (" + std::to_string(sc.regionM) +
                            " m) must be at least 8 x the largest radius_m (" +
                            std::to_string(maxRadius) + " m)");
}

void readMesh(TomlTable& top, Scene& s) {
  auto& m = s.mesh;
  m.tileM = 8.0 * s.scatter.regionM;
  if (auto t = top.optTable("mesh")) {
    m.errorM = t->number("error_m", m.errorM);
    t->requireRange("error_m", m.errorM, 0.001, 1000.0);
    m.lods = int(t->integer("lods", m.lods));
    if (m.lods < 1 || m.lods > 8) t->fail("lods", "expected 1..8");
    if (auto tm = t->optNumber("tile_m")) {
      const double k = *tm / s.scatter.regionM;
      if (!(k >= 1.0) || std::abs(k - std::round(k)) > 1e-9)
        t->fail("tile_m", "expected a whole multiple of scatter.region_m (" +
                              std::to_string(s.scatter.regionM) + " m), got " +
                              std::to_string(*tm));
      m.tileM = *tm;
    }
    m.keepShoreline = t->boolean("keep_shoreline", m.keepShoreline);
    t->finish();
  }
}

void readTown(TomlTable& top, Scene& s) {
  auto& o = s.town;
  auto t = top.optTable("town");
  if (!t) return;
  o.enabled = t->boolean("enabled", o.enabled);
  o.streetM = t->number("street_m", o.streetM);
  t->requireRange("street_m", o.streetM, 2.0, 100.0);
  if (auto b = t->optNumbers("block_m", 2)) {
    o.blockLengthM = (*b)[0], o.blockDepthM = (*b)[1];
    if (!(o.blockLengthM >= 10 && o.blockLengthM <= 1000 && o.blockDepthM >= 10 &&
          o.blockDepthM <= 1000))
      t->fail("block_m", "expected [length, depth] of a block, each 10..1000 m");
  }
  if (auto l = t->optNumbers("lot_width_m", 2)) {
    o.lotMinM = (*l)[0], o.lotMaxM = (*l)[1];
    if (!(o.lotMinM >= 4 && o.lotMaxM >= o.lotMinM && o.lotMaxM <= 200))
      t->fail("lot_width_m", "expected [min, max] lot frontages with 4 <= min <= max <= 200 m");
  }
  o.emptyLotShare = t->number("empty_lot_share", o.emptyLotShare);
  t->requireRange("empty_lot_share", o.emptyLotShare, 0.0, 0.95);
  o.districtM = t->number("district_m", o.districtM);
  t->requireRange("district_m", o.districtM, 50.0, 10000.0);
  if (auto w = t->optNumbers("storey_weights", 6)) {
    double sum = 0;
    for (std::size_t k = 0; k < 6; ++k) {
      if (!((*w)[k] >= 0)) t->fail("storey_weights", "expected 6 weights >= 0 (1..6 storeys)");
      o.storeyWeights[k] = (*w)[k];
      sum += (*w)[k];
    }
    if (!(sum > 0)) t->fail("storey_weights", "expected at least one weight above 0");
  }
  o.storeyM = t->number("storey_m", o.storeyM);
  t->requireRange("storey_m", o.storeyM, 2.0, 6.0);
  o.tiledRoofShare = t->number("tiled_roof_share", o.tiledRoofShare);
  t->requireRange("tiled_roof_share", o.tiledRoofShare, 0.0, 1.0);
  o.minOnBuilt = t->number("min_on_built", o.minOnBuilt);
  t->requireRange("min_on_built", o.minOnBuilt, 0.5, 1.0);
  if (auto m = t->optInteger("max_buildings")) {
    if (*m < 1 || *m > 50'000'000) t->fail("max_buildings", "expected 1..50000000");
    o.maxBuildings = std::size_t(*m);
  }
  t->finish();
}

// Values the scene file says once that more than one stage reads: each stage's
// options hold their own copy, so a stage needs nothing else of the scene.
void resolveCopies(Scene& s) {
  s.georeference.fileLabel = s.file.filename().string();
  s.georeference.seed = s.seed;
  s.town.seed = s.seed;
  s.classify.landAboveM = s.sea.coastHeightM;
  s.classify.seed = s.seed;
  s.dem.fileLabel = s.file.filename().string();
  s.dem.seaLevelM = s.sea.seaLevelM;
  s.dem.coastHeightM = s.sea.coastHeightM;
  s.dem.minImageShare = s.sea.minImageShare;
  s.dem.waterShare = s.sea.waterShare;
  s.dem.minAreaM2 = s.sea.minAreaM2;
  s.texturing.fileLabel = s.file.filename().string();
  s.texturing.seed = s.seed;
  s.texturing.maxImagePixels = s.georeference.limits.maxImagePixels;
  if (s.light.imageAcquired)
    s.texturing.imageAcquiredS = double(s.light.imageAcquired->unixSeconds);
  s.texturing.imageSurfaceReflectance = s.light.imageSurfaceReflectance;
  s.scatter.seed = s.seed;
  s.scatter.splatCellM = s.texturing.cellM;
  s.scatter.seaLevelM = s.sea.seaLevelM;
  s.mesh.seaLevelM = s.sea.seaLevelM;
}

} // namespace

std::uint64_t objectSeed(std::uint64_t sceneSeed, const std::string& name, std::uint64_t salt) {
  std::uint64_t h = 0xcbf29ce484222325ull; // FNV-1a of the name
  for (unsigned char c : name)
    h = (h ^ c) * 0x100000001b3ull;
  return geo::mix64(sceneSeed ^ geo::mix64(h ^ geo::mix64(salt)));
}

Scene loadScene(const std::filesystem::path& file) {
  return loadSceneTable(scene::resolvePreset(scene::parseTomlFile(file.string()), file.string()),
                        file);
}

Scene loadSceneTable(const toml::table& root, const std::filesystem::path& file) {
  Scene s;
  s.file = file;
  s.dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  TomlTable top(root, "", std::make_shared<const std::string>(file.string()));

  if (auto t = top.optTable("scene")) {
    s.name = t->string("name", file.stem().string());
    s.preset = t->choice("preset", scene::presetNames(), scene::kDefaultPreset);
    if (auto seed = t->optInteger("seed")) {
      if (*seed < 0) t->fail("seed", "expected a non-negative integer");
      s.seed = std::uint64_t(*seed);
    }
    t->finish();
  } else {
    s.name = file.stem().string();
  }

  if (auto t = top.optTable("dem")) {
    s.georeference.dem = readRaster(*t, s, "dem", 1);
    const std::string is = t->choice("nodata_is", {"auto", "sea", "fill"}, "auto");
    s.dem.nodataIs = is == "sea" ? NodataIs::Sea : is == "fill" ? NodataIs::Fill : NodataIs::Auto;
    s.georeference.implausible = t->choice("implausible", {"error", "nodata"}, "error") == "nodata"
                                     ? Implausible::Nodata
                                     : Implausible::Error;
    t->finish();
  }
  if (auto t = top.optTable("synthetic")) {
    if (s.georeference.dem) t->fail("origin_lat", "give either [dem] or [synthetic], not both");
    s.georeference.synthetic = readSynthetic(*t);
  }
  if (!s.georeference.dem && !s.georeference.synthetic)
    throw InputError(file.string() + ": the scene needs a [dem] table (a DEM raster) or a "
                                     "[synthetic] table (an fBm heightmap)");
  if (auto t = top.optTable("image")) {
    s.georeference.image = readRaster(*t, s, "image", 3);
    if (auto extra = t->optTable("extra_bands")) {
      for (const std::string& name : extra->keys()) {
        const std::int64_t b = extra->integer(name, 0);
        if (b < 1 || b > 100000) extra->fail(name, "expected a 1-based band number");
        auto& img = *s.georeference.image;
        img.extraBandNames.push_back(name);
        img.extraBands.push_back(int(b));
      }
      extra->finish();
    }
    if (auto a = t->optString("acquired")) s.light.imageAcquired = readMoment(*t, "acquired", *a);
    s.light.imageSurfaceReflectance = t->boolean("surface_reflectance", false);
    if (auto r = t->optNumbers("value_range", 2)) {
      if (!((*r)[1] > (*r)[0])) t->fail("value_range", "expected [low, high] with low < high");
      s.georeference.image->valueRange = std::array<double, 2>{(*r)[0], (*r)[1]};
    }
    t->finish();
  }

  if (auto t = top.optTable("frame")) {
    const std::string p = t->choice("projection", {"enu", "utm"}, "enu");
    s.georeference.frame.projection = p == "utm" ? geo::Projection::Utm : geo::Projection::Enu;
    if (auto c = t->optNumber("cell_m")) {
      // Below a centimetre a grid is a mistake (and its cell count overflows).
      t->requireRange("cell_m", *c, 0.01, 100000.0);
      s.georeference.frame.cellM = *c;
    }
    if (t->has("extent_lonlat")) s.georeference.frame.extent = readLonLatBox(*t, "extent_lonlat");
    if (s.georeference.synthetic && s.georeference.frame.extent)
      t->fail("extent_lonlat", "a synthetic terrain's extent is given by its size and origin");
    t->finish();
  }

  readClasses(top, s);
  if (!s.classify.classes.classes.empty())
    s.classify.classes.fallback = int(s.classify.classes.classes.size()) - 1; // the catch-all
  if (auto t = top.optTable("landcover")) readLandcover(*t, s);
  if (auto t = top.optTable("osm")) readOsm(*t, s);
  if (auto t = top.optTable("classify"))
    readClassifySettings(*t, s);
  else if (const std::string m = defaultMethod(s); m != "hsv")
    s.classify.method = m == "landcover" ? ClassifyMethod::Landcover : ClassifyMethod::Osm;
  // A trained classifier learns the classes from labels: no HSV boxes needed.
  // Crops have no colour of their own in an image (a grove is its trees and
  // soil): their classes come from land-cover maps and OpenStreetMap.
  for (std::size_t i = 0; i < s.classify.classes.classes.size(); ++i)
    if (s.classify.method == ClassifyMethod::Hsv && s.classify.classes.classes[i].boxes.empty() &&
        int(i) != s.classify.classes.fallback &&
        s.classify.classes.classes[i].cover != classify::Cover::Crops)
      throw InputError(file.string() + " classes[" + std::to_string(i) + "] (" +
                       s.classify.classes.classes[i].name +
                       "): no hue/sat/val and no ranges, so it can never match; only the "
                       "classify.fallback class and crops classes may have none");
  if (s.georeference.image && s.classify.classes.classes.empty())
    throw InputError(file.string() +
                     ": the scene has an [image] but no [[classes]]: give HSV class "
                     "rules (the Mediterranean set in "
                     "data_samples/haifa_carmel/scene.toml is a start)");
  if (auto t = top.optTable("sea")) readSea(*t, s);
  if (auto t = top.optTable("water")) readWater(*t, s);

  readRasters(top, s);
  readTexturing(top, s);
  readScatter(top, s);
  readMesh(top, s);
  readTown(top, s);

  if (auto t = top.optTable("limits")) {
    if (auto m = t->optInteger("max_cells")) {
      if (*m < 1) t->fail("max_cells", "expected a positive integer");
      s.georeference.limits.maxCells = std::size_t(*m);
    }
    if (auto m = t->optInteger("max_image_pixels")) {
      if (*m < 1) t->fail("max_image_pixels", "expected a positive integer");
      s.georeference.limits.maxImagePixels = std::size_t(*m);
    }
    t->finish();
  }

  if (auto t = top.optTable("light")) {
    if (auto d = t->optString("datetime")) s.light.datetime = readMoment(*t, "datetime", *d);
    s.light.visibilityKm = t->number("visibility_km", s.light.visibilityKm);
    t->requireRange("visibility_km", s.light.visibilityKm, 1.0, 500.0);
    t->finish();
  }

  if (auto t = top.optTable("output")) {
    s.output.hillshade = t->boolean("hillshade", true);
    s.output.sceneGlbMeshopt = t->boolean("scene_glb_meshopt", false);
    s.output.sceneGlbPlainNodes =
        t->choice("scene_glb_plants", {"instanced", "nodes"}, "instanced") == "nodes";
    const std::int64_t nodes = t->integer("scene_glb_plant_nodes", s.output.sceneGlbPlantNodes);
    if (nodes < 1 || nodes > 200000)
      t->fail("scene_glb_plant_nodes", "expected an integer in 1..200000");
    s.output.sceneGlbPlantNodes = int(nodes);
    t->finish();
  }
  top.finish();
  resolveCopies(s);
  return s;
}

} // namespace macchia
