#include "pipeline/test_island.hpp"

#include "classify/classifier.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/geotiff.hpp"
#include "geo/noise.hpp"
#include "geo/synthetic_terrain.hpp"
#include "geo/terrain_params.hpp"
#include "io/toml_table.hpp"
#include "scene/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <toml++/toml.h>

namespace macchia {

namespace {

// An 8-bit colour the rules classify as class k, as close as a coarse search
// finds to the class's legend colour.
geo::Rgb8 colourOf(const classify::Classifier& c, int k,
                   const std::array<std::uint8_t, 3>& legend) {
  geo::Rgb8 best{};
  int bestD = -1;
  for (int r = 2; r < 256; r += 4)
    for (int g = 2; g < 256; g += 4)
      for (int b = 2; b < 256; b += 4) {
        const geo::Rgb8 v{std::uint8_t(r), std::uint8_t(g), std::uint8_t(b)};
        if (c.classOf(v) != k) continue;
        const int d = (r - legend[0]) * (r - legend[0]) + (g - legend[1]) * (g - legend[1]) +
                      (b - legend[2]) * (b - legend[2]);
        if (bestD < 0 || d < bestD) bestD = d, best = v;
      }
  if (bestD < 0) throw InputError("test island: no colour falls in class " + std::to_string(k));
  return best;
}

std::string islandName(double km2) {
  char b[64];
  std::snprintf(b, sizeof b, "test island %g km2", km2);
  return b;
}

int classNamed(const classify::ClassSet& s, classify::Cover cover, const char* preferred) {
  for (std::size_t k = 0; k < s.classes.size(); ++k)
    if (s.classes[k].name == preferred) return int(k);
  for (std::size_t k = 0; k < s.classes.size(); ++k)
    if (s.classes[k].cover == cover) return int(k);
  return s.fallback;
}

} // namespace

TestIsland makeTestIsland(const std::filesystem::path& templateScene,
                          const std::filesystem::path& dir, const TestIslandOptions& o) {
  if (!(o.landKm2 >= 0.01 && o.landKm2 <= 100000))
    throw InputError("test island: --land-km2 expected 0.01..100000");
  if (!(o.cellM >= 1 && o.cellM <= 1000))
    throw InputError("test island: --cell-m expected 1..1000");
  const Scene like = loadScene(templateScene);
  if (like.classify.method != ClassifyMethod::Hsv || like.classify.classes.classes.empty())
    throw InputError("test island: " + templateScene.string() +
                     " must classify with HSV rules (its [[classes]] pick the image's colours)");
  const double gridM = std::sqrt(o.landKm2 * 1e6 / o.gridShare);
  const int n = std::max(16, int(std::ceil(gridM / o.cellM)));
  if (double(n) * n > 60e6) throw InputError("test island: more than 60 M cells; raise --cell-m");
  const geo::LocalFrame frame = geo::LocalFrame::enu(o.originLat, o.originLon);
  const geo::GridSpec spec{n, n, -0.5 * n * o.cellM, 0.5 * n * o.cellM, o.cellM};

  geo::SyntheticTerrainParams p;
  p.fbm.scaleM = 0.35 * n * o.cellM;
  p.fbm.octaves = 8;
  p.minM = -40.0;
  p.maxM = 700.0;
  p.islandFalloff = 0.6;
  p.seed = o.seed;
  geo::Grid<float> z = geo::makeSyntheticTerrain(spec, p);
  // Shift the heights so the requested land area lies above sea level (0.5 m).
  std::vector<float> sorted(z.values().begin(), z.values().end());
  const std::size_t landCells =
      std::min(sorted.size() - 1, std::size_t(std::llround(o.landKm2 * 1e6 / (o.cellM * o.cellM))));
  std::nth_element(sorted.begin(), sorted.end() - std::ptrdiff_t(landCells) - 1, sorted.end());
  const float cut = sorted[sorted.size() - landCells - 1];
  for (float& v : z.values())
    v = v - cut + 0.5f;
  const geo::TerrainParams t = geo::computeTerrainParams(z);

  // Cover from height, slope and a second noise field: sea, beach, rock on
  // steep slopes, towns on low gentle land, woods and maquis up the hills,
  // dry and green grass between.
  const auto& cs = like.classify.classes;
  using C = classify::Cover;
  const int sea = classNamed(cs, C::Water, "deep_sea"),
            sand = classNamed(cs, C::Sand, "beach_sand"),
            bare = classNamed(cs, C::Bare, "bare_soil"),
            built = classNamed(cs, C::Built, "built_up"),
            dry = classNamed(cs, C::Grass, "dry_grass"),
            green = classNamed(cs, C::Grass, "green_grass"),
            shrub = classNamed(cs, C::Shrub, "maquis"),
            trees = classNamed(cs, C::Trees, "pine_oak_woodland");
  const classify::Classifier rules(cs);
  std::vector<geo::Rgb8> colour(cs.classes.size());
  for (int k : {sea, sand, bare, built, dry, green, shrub, trees})
    colour[std::size_t(k)] = colourOf(rules, k, cs.classes[std::size_t(k)].colour);
  geo::FbmParams f;
  f.scaleM = 2000.0;
  f.octaves = 5;
  // First the classes height and slope decide (-1: the natural cover's, by the noise m).
  std::vector<int> cls(std::size_t(n) * std::size_t(n), -1);
  std::vector<double> noise(cls.size(), 0.0);
  std::size_t land = 0;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      const std::size_t i = std::size_t(row) * std::size_t(n) + std::size_t(col);
      const float h = z(col, row), s = t.slopeDeg(col, row);
      noise[i] = geo::fbm(o.seed ^ 0xC0FFEEull, spec.centreX(col), spec.centreY(row), f);
      // Towns are their own field: they grow on low, gentle land anywhere.
      const double town = geo::fbm(o.seed ^ 0x70E17ull, spec.centreX(col), spec.centreY(row), f);
      land += h > 0.5f;
      if (h <= 0.5f)
        cls[i] = sea;
      else if (h < 6.0f && s < 12.0f)
        cls[i] = sand;
      else if (s > 32.0f)
        cls[i] = bare;
      else if (h < 80.0f && s < 8.0f && town > 0.2)
        cls[i] = built;
    }
  // The natural cover by the noise, highest first: woods, maquis, dry grass,
  // green grass, then bare ground. Each takes the cells above its threshold,
  // or, given a --share, that share of the land, in the noise's order.
  const std::array<int, 4> natural{trees, shrub, dry, green};
  const std::array<double, 4> threshold{0.18, -0.05, -0.22, -0.32};
  std::array<double, 4> share{-1, -1, -1, -1};
  for (const auto& [name, v] : o.shares) {
    int at = -1;
    for (int q = 0; q < 4; ++q)
      if (cs.classes[std::size_t(natural[std::size_t(q)])].name == name) at = q;
    if (at < 0) {
      std::string names;
      for (int k : natural)
        names += (names.empty() ? "" : ", ") + cs.classes[std::size_t(k)].name;
      throw InputError("test island: --share " + name + ": expected one of " + names);
    }
    if (!(v >= 0 && v <= 1))
      throw InputError("test island: --share " + name + ": expected a land share in 0..1");
    share[std::size_t(at)] = v;
  }
  std::vector<std::size_t> order; // the free cells, by the noise, highest first
  for (std::size_t i = 0; i < cls.size(); ++i)
    if (cls[i] < 0) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return noise[a] > noise[b]; });
  std::size_t taken = 0;
  for (std::size_t q = 0; q < 4; ++q) {
    std::size_t end = taken;
    if (share[q] >= 0)
      end = taken + std::size_t(std::llround(share[q] * double(land)));
    else
      while (end < order.size() && noise[order[end]] > threshold[q])
        ++end;
    if (end > order.size())
      throw InputError("test island: the --share values ask for more land than the sea, beaches, "
                       "rock and towns leave (" +
                       std::to_string(std::llround(100.0 * double(order.size()) /
                                                   double(std::max<std::size_t>(1, land)))) +
                       " % of the land)");
    for (; taken < end; ++taken)
      cls[order[taken]] = natural[q];
  }
  for (; taken < order.size(); ++taken)
    cls[order[taken]] = bare;
  geo::Grid<std::uint8_t> r(spec), g(spec), b(spec);
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      const geo::Rgb8 c =
          colour[std::size_t(cls[std::size_t(row) * std::size_t(n) + std::size_t(col)])];
      r(col, row) = c.r, g(col, row) = c.g, b(col, row) = c.b;
    }
  std::filesystem::create_directories(dir);
  geo::writeGeoTiff((dir / "dem.tif").string(), {&z}, frame);
  geo::writeGeoTiff((dir / "image.tif").string(), {&r, &g, &b}, frame);

  // The scene: the template's tables, with this island's inputs and frame.
  toml::table scene = io::parseTomlFile(templateScene.string());
  scene.insert_or_assign("scene", toml::table{{"name", islandName(o.landKm2)},
                                              {"seed", std::int64_t(o.seed & 0x7FFFFFFFFFFFull)}});
  scene.insert_or_assign("dem", toml::table{{"path", "dem.tif"}});
  scene.insert_or_assign("image", toml::table{{"path", "image.tif"}});
  scene.insert_or_assign("frame", toml::table{{"projection", "enu"}, {"cell_m", o.cellM}});
  if (auto* c = scene["classify"].as_table()) {
    c->erase("training");
    if (auto* h = (*c)["haze"].as_table()) h->insert_or_assign("enabled", false); // flat colours
  }
  if (auto* s = scene["sea"].as_table()) s->erase("reference_shoreline");
  scene.erase("rasters"); // the template's parameter rasters lie elsewhere
  std::ostringstream text;
  text << "# A synthetic test island (macchia test-island), from "
       << templateScene.filename().string() << "'s classes, textures and species.\n"
       << scene << "\n";
  const std::string bytes = text.str();
  geo::writeWholeFile((dir / "scene.toml").string(), bytes.data(), bytes.size());
  TestIsland out;
  out.scene = dir / "scene.toml";
  out.width = out.height = n;
  out.landKm2 = double(land) * o.cellM * o.cellM / 1e6;
  return out;
}

} // namespace macchia
