#include "stages/scattering.hpp"

#include "scatter/grass_scatter.hpp"
#include "stages/texturing.hpp"
#include "weights/weighting.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <tbb/parallel_for.h>
#include <unordered_map>

namespace macchia {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
// A stable counting sort by region.
std::vector<scatter::Plant> byRegion(std::vector<scatter::Plant> plants,
                                     const scatter::RegionGrid& regions) {
  std::vector<std::size_t> at(std::size_t(regions.count()) + 1, 0);
  std::vector<std::uint32_t> region(plants.size());
  for (std::size_t i = 0; i < plants.size(); ++i)
    ++at[(region[i] = std::uint32_t(regions.indexOf(plants[i].x, plants[i].y))) + 1];
  for (std::size_t r = 1; r < at.size(); ++r)
    at[r] += at[r - 1];
  std::vector<scatter::Plant> out(plants.size());
  for (std::size_t i = 0; i < plants.size(); ++i)
    out[at[region[i]]++] = plants[i];
  return out;
}
} // namespace

geo::Grid<float> highCoverKept(const ScatterOptions& options,
                               const std::optional<Classification>& classes,
                               const geo::GridSpec& grid) {
  if (!classes) return {};
  std::vector<std::size_t> built, water;
  for (std::size_t k = 0; k < classes->classes.classes.size(); ++k) {
    const classify::Cover c = classes->classes.classes[k].cover;
    if (c == classify::Cover::Built) built.push_back(k);
    if (c == classify::Cover::Water) water.push_back(k);
  }
  if (built.empty() && water.empty()) return {};
  const auto& w = classes->weights;
  geo::Grid<float> out(grid);
  tbb::parallel_for(0, grid.height, [&](int r) {
    const double y = grid.centreY(r);
    for (int c = 0; c < grid.width; ++c) {
      const double x = grid.centreX(c);
      double b = 0, wet = 0;
      for (std::size_t k : built)
        b += geo::sampleBilinear(w.perClass[k], x, y);
      for (std::size_t k : water)
        wet += geo::sampleBilinear(w.perClass[k], x, y);
      // Where the image has no data it says nothing about the cover.
      const double seen = w.coverage.empty() ? 1.0 : geo::sampleBilinear(w.coverage, x, y);
      out(c, r) = float(std::clamp(1.0 - seen * (wet + (1.0 - options.gardenShare) * b), 0.0, 1.0));
    }
  });
  return out;
}

geo::GridSpec weightGrid(const ScatterOptions& options, const geo::GridSpec& dem,
                         const scatter::RegionGrid* island) {
  const geo::GridSpec whole = splatGrid(options.splatCellM, dem);
  if (!island) return whole;
  // The island's splat cells (anchored at its corner, as splatGrid anchors
  // them on the island) that cover this DEM grid, within the island's.
  const double cell = whole.cellM;
  const int w = std::max(1, int(std::ceil(island->widthM / cell - 1e-6)));
  const int h = std::max(1, int(std::ceil(island->heightM / cell - 1e-6)));
  const int c0 = std::clamp(int(std::floor((dem.xMinM - island->xMinM) / cell + 1e-9)), 0, w - 1);
  const int c1 = std::clamp(int(std::ceil((dem.xMaxM() - island->xMinM) / cell - 1e-9)), c0 + 1, w);
  const int r0 = std::clamp(int(std::floor((island->yMaxM - dem.yMaxM) / cell + 1e-9)), 0, h - 1);
  const int r1 = std::clamp(int(std::ceil((island->yMaxM - dem.yMinM()) / cell - 1e-9)), r0 + 1, h);
  return {c1 - c0, r1 - r0, island->xMinM + c0 * cell, island->yMaxM - r0 * cell, cell};
}

std::vector<scatter::WeightGrid> speciesWeights(const ScatterOptions& options,
                                                const Georeferenced& geo,
                                                const std::optional<Classification>& classes,
                                                const classify::Coast& coast,
                                                const scatter::RegionGrid* island) {
  std::vector<weights::WeightSpec> specs;
  for (const SpeciesSpec& s : options.species)
    specs.push_back(s.weights);
  const weights::Parameters params(parameterInputs(geo, classes, coast));
  const geo::GridSpec grid = weightGrid(options, geo.elevationM.spec(), island);
  const geo::Grid<float> keep = highCoverKept(options, classes, grid);
  std::vector<scatter::WeightGrid> out;
  weights::streamObjectGrids(specs, params, grid, [&](std::size_t k, geo::Grid<float>&& g) {
    if (!keep.empty() && options.species[k].def.highCover()) {
      const auto kept = keep.values();
      auto w = g.values();
      for (std::size_t i = 0; i < w.size(); ++i)
        w[i] *= kept[i];
    }
    out.push_back(scatter::WeightGrid::from(g, weights::upperBound(specs[k])));
    g = geo::Grid<float>();
  });
  return out;
}

namespace {

std::string lower(std::string s) {
  for (char& c : s)
    c = char(std::tolower(std::uint8_t(c)));
  return s;
}

// Conifers by genus: how a leaf_type=needleleaved tag picks a species.
bool needleleaved(const std::string& speciesName) {
  const std::string g = lower(speciesName.substr(0, speciesName.find(' ')));
  for (const char* n : {"pinus", "cupressus", "cedrus", "abies", "juniperus", "taxus", "picea"})
    if (g == n) return true;
  return false;
}

// The scene species a tagged tree is: its species tag, else its genus, else
// its leaf type, else the scene's first tree species; -1 with none.
int speciesOfTree(const OsmTree& t, const std::vector<scatter::SpeciesDef>& defs, bool& byTag) {
  byTag = false;
  int first = -1, needle = -1, broad = -1;
  for (std::size_t k = 0; k < defs.size(); ++k) {
    if (defs[k].kind != scatter::SpeciesKind::Tree) continue;
    const std::string name = lower(defs[k].name);
    if (!t.species.empty() && name == lower(t.species)) return byTag = true, int(k);
    if (first < 0) first = int(k);
    int& slot = needleleaved(defs[k].name) ? needle : broad;
    if (slot < 0) slot = int(k);
  }
  if (!t.genus.empty())
    for (std::size_t k = 0; k < defs.size(); ++k)
      if (defs[k].kind == scatter::SpeciesKind::Tree &&
          lower(defs[k].name.substr(0, defs[k].name.find(' '))) == lower(t.genus))
        return byTag = true, int(k);
  if (t.leafType == "needleleaved" && needle >= 0) return needle;
  if (t.leafType == "broadleaved" && broad >= 0) return broad;
  return first;
}

// The tagged trees stand as they are, full-grown; plants whose stems they
// would overlap are cleared (the others grew round them).
void placeOsmTrees(std::vector<scatter::Plant>& plants, const std::vector<OsmTree>& trees,
                   const std::vector<scatter::SpeciesDef>& defs, const classify::Coast& coast,
                   const geo::GridSpec& grid, std::uint64_t seed, OsmTreeStats& stats) {
  stats.tagged = trees.size();
  std::vector<scatter::Plant> placed;
  for (const OsmTree& t : trees) {
    const int col = int(std::floor((t.at.x - grid.xMinM) / grid.cellM));
    const int row = int(std::floor((grid.yMaxM - t.at.y) / grid.cellM));
    if (col < 0 || row < 0 || col >= grid.width || row >= grid.height) continue;
    if (coast.wet()(col, row)) continue; // a tree in the sea is a mapping slip
    bool byTag = false;
    const int k = speciesOfTree(t, defs, byTag);
    if (k < 0) continue;
    const auto bits = std::uint32_t(
        geo::mix64(seed ^ std::uint64_t(std::llround(t.at.x * 100)) * 0x9e3779b97f4a7c15ull ^
                   std::uint64_t(std::llround(t.at.y * 100))));
    scatter::Plant p = scatter::makePlant(defs[std::size_t(k)], k, t.at.x, t.at.y,
                                          defs[std::size_t(k)].radiusM, bits);
    p.age = std::uint8_t(std::min(255, defs[std::size_t(k)].maturityAge * 2));
    placed.push_back(p);
    stats.bySpeciesTag += byTag;
  }
  stats.placed = placed.size();
  if (placed.empty()) return;
  // Clear by a grid of buckets as wide as the largest reach.
  double reach = 0;
  for (const auto& d : defs)
    reach = std::max(reach, d.radiusM);
  const double cell = std::max(1.0, 2 * reach);
  std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets;
  auto key = [&](double x, double y) {
    return std::int64_t(std::floor(x / cell)) * 4'000'037 + std::int64_t(std::floor(y / cell));
  };
  for (std::size_t i = 0; i < placed.size(); ++i)
    buckets[key(placed[i].x, placed[i].y)].push_back(i);
  const std::size_t before = plants.size();
  std::erase_if(plants, [&](const scatter::Plant& p) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = buckets.find(key(p.x + dx * cell, p.y + dy * cell));
        if (it == buckets.end()) continue;
        for (const std::size_t i : it->second) {
          const double d = std::hypot(double(p.x) - placed[i].x, double(p.y) - placed[i].y);
          if (d < double(p.radiusM) + placed[i].radiusM) return true;
        }
      }
    return false;
  });
  stats.plantsCleared = before - plants.size();
  plants.insert(plants.end(), placed.begin(), placed.end());
}

} // namespace

std::optional<Scattering> scatterCover(const ScatterOptions& options, const Georeferenced& geo,
                                       const std::optional<Classification>& classes,
                                       const classify::Coast& coast,
                                       const scatter::RegionGrid* regionsIn,
                                       const scatter::RegionGrid* keep) {
  if (options.species.empty()) return std::nullopt;
  std::vector<scatter::WeightGrid> w = speciesWeights(options, geo, classes, coast, regionsIn);
  scatter::CoverField field;
  field.extent = geo.elevationM.spec();
  field.sea = &coast.wet(); // nothing grows in the sea or a lake
  const geo::DemSurface surface(geo.elevationM, options.seaLevelM, &coast.distanceToShoreM);
  field.surface = &surface;
  for (const auto& g : w)
    field.weights.push_back(&g);
  std::vector<scatter::SpeciesDef> defs;
  std::vector<int> grass, high;
  for (std::size_t i = 0; i < options.species.size(); ++i) {
    defs.push_back(options.species[i].def);
    if (options.species[i].planted) continue; // [[crops]] plants it, in rows
    (defs.back().highCover() ? high : grass).push_back(int(i));
  }
  const auto& sc = options;
  const scatter::RegionGrid regions =
      regionsIn ? *regionsIn : scatter::RegionGrid::over(field.extent, sc.regionM);
  const std::uint64_t seed = geo::mix64(options.seed ^ 0x53434154544552ull); // "SCATTER"

  Scattering out;
  // Crop land's high cover: rows along each field (scatter/crop_rows.hpp).
  const auto plantCrops = [&](std::vector<scatter::Plant>& plants) {
    if (!classes || sc.crops.empty()) return;
    std::vector<bool> isCrops;
    for (const auto& k : classes->classes.classes)
      isCrops.push_back(k.cover == classify::Cover::Crops);
    std::vector<scatter::CropRows> rows;
    for (const CropRowSpec& c : sc.crops)
      rows.push_back({c.classIndex, c.species, c.rowM, c.spacingM});
    out.crops = scatter::placeCropRows(plants, classes->classMap, isCrops, rows, defs,
                                       geo::mix64(seed + 5));
  };
  auto t = std::chrono::steady_clock::now();
  out.grass = scatter::scatterGrass(field, grass, regions, {sc.grassCellM, sc.grassDensity}, seed);
  out.gridSeconds = since(t);
  // The grass weights are spent: on a whole island they are gigabytes the
  // high-cover passes do not read.
  for (int g : grass) {
    w[std::size_t(g)] = scatter::WeightGrid();
    field.weights[std::size_t(g)] = nullptr;
  }

  scatter::CollisionSettings cs;
  cs.attemptsPerPlant = sc.attemptsPerPlant;
  cs.maxPlants = sc.maxPlants;
  cs.targetSeed = geo::mix64(seed ^ 0x54415247455453ull); // "TARGETS"
  if (sc.survival) {
    t = std::chrono::steady_clock::now();
    // The simulation starts sparse; rocks, which never seed, start (and end)
    // at full density, scattered first on their own: where a plant of the
    // second pass lands on one, the rock wins the first competition.
    std::vector<int> rocks, living;
    for (int k : high)
      (defs[std::size_t(k)].kind == scatter::SpeciesKind::Rock ? rocks : living).push_back(k);
    scatter::CollisionSettings startSettings = cs;
    startSettings.densityScale = sc.survivalStart;
    auto start = scatter::scatterHighCover(field, defs, rocks, regions, cs, geo::mix64(seed + 3));
    {
      auto growing = scatter::scatterHighCover(field, defs, living, regions, startSettings,
                                               geo::mix64(seed + 1));
      start.insert(start.end(), growing.begin(), growing.end());
    }
    // Start from a population of mixed ages, as in a grown landscape.
    for (std::size_t i = 0; i < start.size(); ++i) {
      const auto& d = defs[start[i].species];
      start[i].age = std::uint8_t((geo::mix64(seed ^ scatter::placeKey(start[i])) %
                                   std::uint64_t(std::max(1, d.maxAge / 2))));
    }
    const scatter::SpeciesTargets capacity =
        scatter::speciesTargets(field, defs, high, regions, cs);
    out.expectedPerSpecies = capacity.speciesTotals();
    out.plants = scatter::simulateSurvival(field, defs, std::move(start), regions, capacity,
                                           {sc.survivalIterations}, geo::mix64(seed + 2),
                                           &out.survivalStats);
    plantCrops(out.plants);
    if (geo.osm && !geo.osm->trees.empty())
      placeOsmTrees(out.plants, geo.osm->trees, defs, coast, field.extent, seed, out.osmTrees);
    // Region order, as the collision scatter gives it: the files keep
    // neighbours together and the renderer reads a region in one piece.
    out.plants = byRegion(std::move(out.plants), regions);
    out.survivalSeconds = since(t);
  }
  // The collision scatter at full density, for its plot and figures: after
  // the survival run, so the two lists never hold memory at the same time.
  t = std::chrono::steady_clock::now();
  out.collisionOnly =
      scatter::scatterHighCover(field, defs, high, regions, cs, seed, &out.collisionStats);
  out.collisionSeconds = since(t);
  if (!sc.survival) {
    out.plants = out.collisionOnly;
    plantCrops(out.plants);
    out.plants = byRegion(std::move(out.plants), regions);
    if (geo.osm && !geo.osm->trees.empty()) {
      placeOsmTrees(out.plants, geo.osm->trees, defs, coast, field.extent, seed, out.osmTrees);
      out.plants = byRegion(std::move(out.plants), regions);
    }
    out.expectedPerSpecies =
        scatter::speciesTargets(field, defs, high, regions, cs).speciesTotals();
  }
  if (keep) {
    // A tile keeps its core: the halo was there for the core's neighbours.
    const auto outside = [&](const scatter::Plant& p) { return keep->windowIndexOf(p.x, p.y) < 0; };
    std::erase_if(out.plants, outside);
    std::erase_if(out.collisionOnly, outside);
    out.plants = byRegion(std::move(out.plants), *keep);
    std::vector<std::vector<scatter::GrassInstance>> perRegion(std::size_t(keep->count()));
    for (int r = 0; r < keep->count(); ++r) {
      const int c = keep->islandCol(r) - regions.col0, row = keep->islandRow(r) - regions.row0;
      perRegion[std::size_t(r)] =
          std::move(out.grass.perRegion[std::size_t(row * regions.cols + c)]);
    }
    out.grass.perRegion = std::move(perRegion);
    out.grass.regions = *keep;
    out.expectedPerSpecies = scatter::speciesTargets(field, defs, high, *keep, cs).speciesTotals();
  }
  out.placedPerSpecies.assign(defs.size(), 0);
  for (const auto& p : out.plants)
    ++out.placedPerSpecies[p.species];
  return out;
}

} // namespace macchia
