#include "scene/scene.hpp"

#include "geo/error.hpp"
#include "scene/toml_reader.hpp"

namespace macchia {

namespace {

using scene::TomlTable;

geo::Resampling readResampling(TomlTable& t) {
  const std::string r = t.choice("resampling", {"nearest", "bilinear", "cubic"}, "bilinear");
  if (r == "nearest") return geo::Resampling::Nearest;
  if (r == "cubic") return geo::Resampling::Cubic;
  return geo::Resampling::Bilinear;
}

geo::LonLatBox readBox(TomlTable& t, std::string_view key) {
  auto v = t.optNumbers(key, 4);
  geo::LonLatBox b{(*v)[0], (*v)[1], (*v)[2], (*v)[3]};
  if (!(b.west >= -180 && b.east <= 180 && b.south >= -90 && b.north <= 90))
    t.fail(key, "expected [west, south, east, north] in degrees within -180..180 / -90..90");
  if (!b.valid()) t.fail(key, "expected [west, south, east, north] with west < east and south < north");
  return b;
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
  if (t.has("bounds_lonlat")) in.options.boundsLonLat = readBox(t, "bounds_lonlat");
  in.options.nodata = t.optNumber("nodata");
  if (auto b = t.optNumbers("bands", std::size_t(bandCount))) {
    for (double v : *b) {
      if (v < 1 || v != double(int(v))) t.fail("bands", "expected 1-based band numbers");
      in.bands.push_back(int(v));
    }
  } else {
    for (int i = 1; i <= bandCount; ++i) in.bands.push_back(i);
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
  s.width = int(w);
  s.height = int(h);
  s.cellM = t.number("cell_m", 10.0);
  t.requirePositive("cell_m", s.cellM);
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
  p.maxM = t.number("max_m", 400.0);
  if (!(p.maxM > p.minM)) t.fail("max_m", "expected max_m > min_m");
  p.islandFalloff = t.number("island_falloff", 0.0);
  t.requireRange("island_falloff", p.islandFalloff, 0.0, 1.0);
  t.finish();
  return s;
}

} // namespace

Scene loadScene(const std::filesystem::path& file) {
  Scene s;
  s.file = file;
  s.dir = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  const toml::table root = scene::parseTomlFile(file.string());
  TomlTable top(root, "", std::make_shared<const std::string>(file.string()));

  if (auto t = top.optTable("scene")) {
    s.name = t->string("name", file.stem().string());
    if (auto seed = t->optInteger("seed")) {
      if (*seed < 0) t->fail("seed", "expected a non-negative integer");
      s.seed = std::uint64_t(*seed);
    }
    t->finish();
  } else {
    s.name = file.stem().string();
  }

  if (auto t = top.optTable("dem")) {
    s.dem = readRaster(*t, s, "dem", 1);
    t->finish();
  }
  if (auto t = top.optTable("synthetic")) {
    if (s.dem) t->fail("origin_lat", "give either [dem] or [synthetic], not both");
    s.synthetic = readSynthetic(*t);
  }
  if (!s.dem && !s.synthetic)
    throw InputError(file.string() + ": the scene needs a [dem] table (a DEM raster) or a "
                                     "[synthetic] table (an fBm heightmap)");
  if (auto t = top.optTable("image")) {
    s.image = readRaster(*t, s, "image", 3);
    if (auto r = t->optNumbers("value_range", 2)) {
      if (!((*r)[1] > (*r)[0])) t->fail("value_range", "expected [low, high] with low < high");
      s.image->valueRange = std::array<double, 2>{(*r)[0], (*r)[1]};
    }
    t->finish();
  }

  if (auto t = top.optTable("frame")) {
    const std::string p = t->choice("projection", {"enu", "utm"}, "enu");
    s.frame.projection = p == "utm" ? geo::Projection::Utm : geo::Projection::Enu;
    if (auto c = t->optNumber("cell_m")) {
      t->requirePositive("cell_m", *c);
      s.frame.cellM = *c;
    }
    if (t->has("extent_lonlat")) s.frame.extent = readBox(*t, "extent_lonlat");
    if (s.synthetic && s.frame.extent)
      t->fail("extent_lonlat", "a synthetic terrain's extent is given by its size and origin");
    t->finish();
  }

  if (auto t = top.optTable("limits")) {
    if (auto m = t->optInteger("max_cells")) {
      if (*m < 1) t->fail("max_cells", "expected a positive integer");
      s.limits.maxCells = std::size_t(*m);
    }
    if (auto m = t->optInteger("max_image_pixels")) {
      if (*m < 1) t->fail("max_image_pixels", "expected a positive integer");
      s.limits.maxImagePixels = std::size_t(*m);
    }
    t->finish();
  }

  if (auto t = top.optTable("output")) {
    s.output.hillshade = t->boolean("hillshade", true);
    t->finish();
  }
  top.finish();
  return s;
}

} // namespace macchia
