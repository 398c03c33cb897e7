#pragma once
// Every field of every stage's options, listed once, with its scene-file key.
// Walkers over these lists make the stage cache keys (pipeline/stage_keys.cpp),
// the viewer panel's editable numbers (app/editor) and the test that changing
// any field changes its stage's key, so no field can be forgotten by one of them.
//
// A field's path is its TOML key path ("sea.sea_level_m", "species.2.radius_m",
// "classes.0.hue.1"), so a walker can find it in the scene file's table.
#include "scene/scene.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace macchia::scene {

// How the viewer panel offers a number: its label and slider range (no range:
// not offered).
struct Offer {
  std::string label;
  double lo = 0, hi = 0;
  bool offered() const { return hi > lo; }
};

// The walk over the fields; Derived implements
//   template <class T> void onLeaf(T& value, const Offer&, bool copy)
//   void onFile(std::filesystem::path&)
//   template <class T> void onOptional(std::optional<T>&)   (before its fields)
//   template <class T> void onList(std::vector<T>&)         (before its items)
// and reads path() / elementName() for where it is.
template <class Derived> class FieldWalker {
public:
  template <class T> void leaf(std::string_view key, T& value, Offer offer = {}) {
    push(key);
    self().onLeaf(value, offer, false);
    pop(key);
  }
  // A copy of a value the scene file gives under another key (`absoluteKey`):
  // part of this stage's key, not editable here.
  template <class T> void copy(std::string_view absoluteKey, T& value) {
    auto saved = std::move(path_);
    path_.clear();
    push(absoluteKey);
    self().onLeaf(value, Offer{}, true);
    path_ = std::move(saved);
  }
  void file(std::string_view key, std::filesystem::path& p) {
    push(key);
    self().onFile(p);
    pop(key);
  }
  // A nested table; an empty key keeps the fields at this level.
  template <class T> void object(std::string_view key, T& x) {
    push(key);
    fields(self(), x);
    pop(key);
  }
  template <class T> void optional(std::string_view key, std::optional<T>& x) {
    push(key);
    self().onOptional(x);
    if (x) fields(self(), *x);
    pop(key);
  }
  // An array of tables; `first` numbers the items from there (TOML index).
  template <class T, class Name>
  void list(std::string_view key, std::vector<T>& xs, Name nameOf, std::size_t first = 0) {
    push(key);
    self().onList(xs);
    for (std::size_t i = 0; i < xs.size(); ++i) {
      const std::string k = std::to_string(first + i);
      push(k);
      names_.push_back(nameOf(xs[i]));
      fields(self(), xs[i]);
      names_.pop_back();
      pop(k);
    }
    pop(key);
  }
  template <class T> void list(std::string_view key, std::vector<T>& xs) {
    list(key, xs, [](const T&) { return std::string(); });
  }

  // Keys from the root table, e.g. {"species", "2", "radius_m"}.
  const std::vector<std::string>& path() const { return path_; }
  std::string dotted() const {
    std::string s;
    for (const auto& k : path_)
      s += (s.empty() ? "" : ".") + k;
    return s;
  }
  // The name of the innermost named list item ("" at top level).
  std::string elementName() const {
    for (auto it = names_.rbegin(); it != names_.rend(); ++it)
      if (!it->empty()) return *it;
    return {};
  }
  // The top-level table of the current field ("sea", "species", ...).
  std::string group() const { return path_.empty() ? std::string() : path_.front(); }

private:
  Derived& self() { return static_cast<Derived&>(*this); }
  void push(std::string_view key) {
    std::size_t start = 0;
    while (!key.empty() && start <= key.size()) {
      const std::size_t dot = key.find('.', start);
      path_.emplace_back(key.substr(start, dot == std::string_view::npos ? dot : dot - start));
      if (dot == std::string_view::npos) break;
      start = dot + 1;
    }
  }
  void pop(std::string_view key) {
    if (key.empty()) return;
    const std::size_t parts = 1 + std::size_t(std::count(key.begin(), key.end(), '.'));
    path_.resize(path_.size() - parts);
  }
  std::vector<std::string> path_;
  std::vector<std::string> names_;
};

// ---- Inputs -----------------------------------------------------------------

// An optional file: its content is the field.
template <class V> void fields(V& v, std::filesystem::path& p) {
  v.file("", p);
}

template <class V> void fields(V& v, geo::LonLatBox& b) {
  v.leaf("0", b.west);
  v.leaf("1", b.south);
  v.leaf("2", b.east);
  v.leaf("3", b.north);
}

template <class V> void fields(V& v, RasterInput& r) {
  // The files' content, not their names: a copy elsewhere builds the same.
  for (std::size_t i = 0; i < r.paths.size(); ++i)
    v.file("paths." + std::to_string(i), r.paths[i]);
  v.leaf("crs", r.options.crs);
  v.leaf("assign_crs", r.options.assignCrs);
  v.optional("bounds_lonlat", r.options.boundsLonLat);
  v.leaf("nodata", r.options.nodata);
  v.leaf("bands", r.bands);
  v.leaf("value_range", r.valueRange);
  v.leaf("resampling", r.resampling);
  v.leaf("extra_band_names", r.extraBandNames);
  v.leaf("extra_bands", r.extraBands);
}

template <class V> void fields(V& v, SyntheticInput& s) {
  v.leaf("origin_lat", s.originLat);
  v.leaf("origin_lon", s.originLon);
  v.leaf("width", s.width);
  v.leaf("height", s.height);
  v.leaf("cell_m", s.cellM);
  v.leaf("scale_m", s.params.fbm.scaleM);
  v.leaf("octaves", s.params.fbm.octaves);
  v.leaf("persistence", s.params.fbm.persistence);
  v.leaf("lacunarity", s.params.fbm.lacunarity);
  v.leaf("min_m", s.params.minM);
  v.leaf("max_m", s.params.maxM);
  v.leaf("island_falloff", s.params.islandFalloff);
}

template <class V> void fields(V& v, CustomRaster& r) {
  v.leaf("name", r.name);
  v.object("", r.input);
}

template <class V> void fields(V& v, GeoreferenceOptions& g) {
  v.copy("scene.seed", g.seed);
  v.optional("dem", g.dem);
  v.optional("synthetic", g.synthetic);
  v.optional("image", g.image);
  v.optional("landcover", g.landcover);
  v.optional("osm", g.osm);
  v.leaf("frame.projection", g.frame.projection);
  v.leaf("frame.cell_m", g.frame.cellM);
  v.leaf("frame.image_on_dem_grid", g.frame.imageOnDemGrid);
  v.optional("frame.extent_lonlat", g.frame.extent);
  v.list("rasters", g.rasters, [](const CustomRaster& r) { return r.name; });
  v.leaf("limits.max_cells", g.limits.maxCells);
  v.leaf("limits.max_image_pixels", g.limits.maxImagePixels);
  v.leaf("dem.implausible", g.implausible);
}

template <class V> void fields(V& v, DemOptions& d) {
  v.leaf("dem.nodata_is", d.nodataIs);
  v.copy("sea.sea_level_m", d.seaLevelM);
  v.copy("sea.coast_height_m", d.coastHeightM);
  v.copy("sea.min_image_share", d.minImageShare);
  v.copy("sea.water_share", d.waterShare);
  v.copy("sea.fuse_image", d.fuseImage);
  v.copy("sea.from", d.seaFromOsm);
  v.copy("sea.min_area_m2", d.minAreaM2);
  v.leaf("water.lakes", d.lakes);
  v.leaf("water.lake_min_area_m2", d.lakeMinAreaM2);
  v.leaf("water.image_lakes", d.imageLakes);
  v.leaf("water.image_lake_min_area_m2", d.imageLakeMinAreaM2);
}

// ---- Classes ------------------------------------------------------------------

template <class V> void fields(V& v, classify::HsvBox& b) {
  // The panel labels these "<class>: hue min" and so on.
  struct Channel {
    const char* key;
    classify::Range* range;
    double hi;
  };
  for (const Channel& c :
       {Channel{"hue", &b.hue, 360.0}, Channel{"sat", &b.sat, 1.0}, Channel{"val", &b.val, 1.0}}) {
    const std::string k = c.key;
    v.leaf(k + ".0", c.range->lo, Offer{k + " min", 0, c.hi});
    v.leaf(k + ".1", c.range->hi, Offer{k + " max", 0, c.hi});
  }
}

template <class V> void fields(V& v, classify::ClassDef& c) {
  v.leaf("name", c.name);
  v.leaf("cover", c.cover);
  v.leaf("colour", c.colour);
  // The first box may be written in the class's own table (hue = ..., no [[ranges]]).
  std::vector<classify::HsvBox> rest;
  if (c.ownBox && !c.boxes.empty()) {
    v.object("", c.boxes.front());
    rest.assign(c.boxes.begin() + 1, c.boxes.end());
  } else {
    rest = c.boxes;
  }
  v.list("ranges", rest);
  c.boxes.resize(c.ownBox && !c.boxes.empty() ? 1 : 0);
  c.boxes.insert(c.boxes.end(), rest.begin(), rest.end());
  v.leaf("own_box", c.ownBox);
}

template <class V> void fields(V& v, LandcoverSettings& l) {
  v.leaf("codes", l.codes);
  std::vector<double> codes;
  std::vector<int> classes;
  for (const auto& [code, k] : l.classOf)
    codes.push_back(code), classes.push_back(k);
  v.leaf("class_of.codes", codes);
  v.leaf("class_of.classes", classes);
}

template <class V> void fields(V& v, OsmInput& o) {
  v.file("path", o.path);
}

template <class V> void fields(V& v, OsmClassSettings& o) {
  std::string tags;
  std::vector<int> classes;
  for (const auto& [tag, k] : o.classOfTag)
    tags += tag + "\n", classes.push_back(k);
  v.leaf("class_of.tags", tags);
  v.leaf("class_of.classes", classes);
  v.leaf("override", o.overrideImage);
  v.leaf("buildings", o.buildings);
  v.leaf("roads", o.roads);
}

template <class V> void fields(V& v, classify::TerrainClassRules& r) {
  v.leaf("flat", r.flat);
  v.leaf("gentle", r.gentle);
  v.leaf("steep", r.steep);
  v.leaf("cliff", r.cliff);
  v.leaf("high", r.high);
  v.leaf("summit", r.summit);
  v.leaf("gentle_deg", r.gentleDeg);
  v.leaf("steep_deg", r.steepDeg);
  v.leaf("cliff_deg", r.cliffDeg);
  v.leaf("woodland_above_m", r.woodlandAboveM);
  v.leaf("shaded_woodland_deg", r.shadedWoodlandDeg);
  v.leaf("treeline_m", r.treelineM);
  v.leaf("bare_above_m", r.bareAboveM);
}

template <class V> void fields(V& v, ClassifyOptions& c) {
  v.leaf("classify.method", c.method);
  v.leaf("classify.training_from", c.trainingFrom);
  v.optional("landcover", c.landcover);
  v.optional("classify.terrain", c.terrain);
  v.optional("osm", c.osm);
  v.list("classes", c.classes.classes, [](const classify::ClassDef& d) { return d.name; });
  v.optional("classify.training", c.training);
  v.leaf("classify.forest.trees", c.forest.trees);
  v.leaf("classify.forest.max_depth", c.forest.maxDepth);
  v.leaf("classify.forest.min_samples", c.forest.minSamples);
  v.leaf("classify.forest.window_px", c.forest.windowPx);
  v.leaf("classify.forest.folds", c.forest.folds);
  v.leaf("classify.forest.block_m", c.forest.blockM);
  v.copy("scene.seed", c.seed);
  v.leaf("classify.fallback", c.classes.fallback);
  v.leaf("classify.min_area_px", c.minAreaPx);
  v.leaf("classify.smoothing_m", c.smoothingM);
  v.leaf("classify.haze.enabled", c.haze.enabled);
  v.leaf("classify.haze.percentile", c.haze.darkPercentile);
  v.leaf("classify.haze.scattering_exponent", c.haze.scatteringExponent);
  v.leaf("classify.haze.wavelengths_nm", c.haze.wavelengthsNm);
  v.leaf("classify.haze.strength", c.haze.strength);
  v.copy("sea.coast_height_m", c.landAboveM);
}

// ---- Sea ----------------------------------------------------------------------

template <class V> void fields(V& v, CoastOptions& z) {
  v.leaf("sea.sea_level_m", z.seaLevelM, Offer{"sea level (m)", -5, 20});
  v.leaf("sea.coast_height_m", z.coastHeightM, Offer{"coastal height h_c (m)", 0, 50});
  v.leaf("sea.coast_blend_m", z.coastBlendM);
  v.leaf("sea.min_area_m2", z.minAreaM2);
  v.leaf("sea.min_image_share", z.minImageShare);
  v.leaf("sea.water_share", z.waterShare);
}

// ---- Weights (Eq. 1) ------------------------------------------------------------

// The panel's range for a factor's min / max, by what it reads.
inline Offer factorOffer(const weights::Factor& f, const std::string& label) {
  using K = weights::ParamRef::Kind;
  switch (f.param.kind) {
  case K::Slope:
    return {label, 0, 90};
  case K::Aspect:
    return {label, 0, 360};
  case K::Class:
    return {};
  case K::Spread:
    return {label, 0, 1};
  default:
    return {label, -100, 3000};
  }
}

template <class V> void fields(V& v, weights::Factor& f) {
  const std::string p = f.param.name();
  v.leaf("param", f.param.kind);
  v.leaf("raster", f.param.custom);
  v.leaf("classes", f.param.classes);
  v.leaf("spread.scale_m", f.param.spread.scaleM);
  v.leaf("spread.octaves", f.param.spread.octaves);
  v.leaf("spread.persistence", f.param.spread.persistence);
  v.leaf("spread.lacunarity", f.param.spread.lacunarity);
  v.leaf("spread.seed", f.param.spreadSeed);
  const std::string mn = p + " min", mx = p + " max";
  v.leaf("min", f.min, factorOffer(f, mn));
  v.leaf("max", f.max, factorOffer(f, mx));
  v.leaf("curve", f.curve.kind);
  const bool trapezoid = f.curve.kind == weights::Curve::Kind::Trapezoid;
  const std::string lo = p + " ramp low", hi = p + " ramp high";
  v.leaf("ramp.0", f.curve.rampLow, trapezoid ? Offer{lo, 0, 1} : Offer{});
  v.leaf("ramp.1", f.curve.rampHigh, trapezoid ? Offer{hi, 0, 1} : Offer{});
  for (std::size_t k = 0; k < f.curve.points.size(); ++k) {
    const std::string w = p + " point " + std::to_string(k) + " weight";
    v.leaf("points." + std::to_string(2 * k), f.curve.points[k].first);
    v.leaf("points." + std::to_string(2 * k + 1), f.curve.points[k].second, Offer{w, 0, 1});
  }
}

template <class V> void fields(V& v, weights::WeightSpec& w) {
  v.leaf("name", w.name);
  v.list("weights", w.factors);
}

// ---- Texturing ----------------------------------------------------------------

template <class V> void fields(V& v, TextureDef& t) {
  v.leaf("name", t.name);
  v.leaf("procedural", t.kind);
  v.leaf("is_procedural", t.procedural);
  if (!t.procedural) v.file("path", t.path);
  v.leaf("tile_m", t.tileM, Offer{"tile (m)", 0.5, 50});
  v.leaf("tint", t.tint);
  v.object("", t.weights);
}

template <class V> void fields(V& v, TextureOptions& t) {
  v.copy("scene.seed", t.seed);
  v.leaf("texturing.cell_m", t.cellM);
  v.leaf("texturing.texture_size", t.textureSize);
  v.leaf("texturing.fallback", t.fallback);
  v.leaf("texturing.image_blend", t.imageBlend);
  v.leaf("texturing.delight", t.delight);
  v.leaf("texturing.detail_tint", t.detailTint);
  v.copy("image.acquired", t.imageAcquiredS);
  v.copy("image.surface_reflectance", t.imageSurfaceReflectance);
  v.copy("limits.max_image_pixels", t.maxImagePixels);
  v.list("textures", t.textures, [](const TextureDef& d) { return d.name; });
}

// ---- Scatter ----------------------------------------------------------------------

template <class V> void fields(V& v, SpeciesSpec& s) {
  auto& d = s.def;
  const bool high = d.highCover();
  v.leaf("name", d.name);
  v.leaf("kind", d.kind);
  v.leaf("model", s.model);
  v.leaf("planted", s.planted);
  v.leaf("height_m.0", d.heightMinM);
  v.leaf("height_m.1", d.heightMaxM);
  v.leaf("colour", d.colour);
  v.leaf("radius_m", d.radiusM, high ? Offer{"radius (m)", 0.1, 10} : Offer{});
  v.leaf("crown_radius_m.0", d.crownMinM);
  v.leaf("crown_radius_m.1", d.crownMaxM);
  v.leaf("density_per_ha", d.densityPerHa, high ? Offer{"density (/ha)", 1, 4000} : Offer{});
  v.leaf("seed_radius_m", d.seedRadiusM);
  v.leaf("seeds_per_iteration", d.seedsPerIteration);
  v.leaf("maturity_age", d.maturityAge);
  v.leaf("max_age", d.maxAge);
  v.leaf("growth", d.growth);
  v.object("", s.weights);
}

template <class V> void fields(V& v, CropRowSpec& c) {
  v.leaf("class", c.className);
  v.leaf("species", c.speciesName);
  v.leaf("row_m", c.rowM);
  v.leaf("spacing_m", c.spacingM);
}

template <class V> void fields(V& v, ScatterOptions& s) {
  v.copy("scene.seed", s.seed);
  v.copy("texturing.cell_m", s.splatCellM);
  v.copy("sea.sea_level_m", s.seaLevelM);
  v.leaf("scatter.region_m", s.regionM);
  v.leaf("scatter.grass_cell_m", s.grassCellM);
  v.leaf("scatter.grass_density", s.grassDensity, Offer{"grass density", 0, 4});
  v.leaf("scatter.high_cover", s.survival);
  v.leaf("scatter.attempts_per_plant", s.attemptsPerPlant);
  v.leaf("scatter.survival_iterations", s.survivalIterations);
  v.leaf("scatter.survival_start", s.survivalStart);
  v.leaf("scatter.garden_share", s.gardenShare);
  v.leaf("scatter.max_plants", s.maxPlants);
  v.list("species", s.species, [](const SpeciesSpec& p) { return p.def.name; });
  v.list("crops", s.crops, [](const CropRowSpec& c) { return c.className; });
}

// ---- Mesh ---------------------------------------------------------------------------

template <class V> void fields(V& v, MeshOptions& m) {
  v.leaf("mesh.error_m", m.errorM);
  v.leaf("mesh.lods", m.lods);
  v.leaf("mesh.tile_m", m.tileM);
  v.leaf("mesh.keep_shoreline", m.keepShoreline);
  v.copy("sea.sea_level_m", m.seaLevelM);
}

} // namespace macchia::scene
