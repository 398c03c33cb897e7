#include "pipeline/build_estimate.hpp"

#include "geo/error.hpp"
#include "pipeline/size_checks.hpp"
#include "scatter/collision_scatter.hpp"
#include "stages/classification.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/scattering.hpp"
#include "stages/texturing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia {

namespace {

// Bytes and seconds a build spends per unit, measured on the sample (peak RSS
// over its sizes; stage seconds on a 2-core machine) and the DEM-only 30 m
// two-tile build, rounded up. The grids' bytes are size_checks.cpp's.
constexpr double kBytesPerPlant =
    160.0;                             // the pool, the collision copy, the spatial grid, the files
constexpr double kBytesPerGrass = 8.0; // an instance and its share of the files
constexpr double kSecondsFixed = 1.0;
constexpr double kSecondsPerDemCell = 1.1e-6;    // sky view, coast, mesh, rasters
constexpr double kSecondsPerImagePixel = 0.1e-6; // warp, classes
constexpr double kSecondsPerSplatTexelTexture = 0.35e-6;
constexpr double kSecondsPerPlant = 5.5e-6; // the survival run's 12 iterations
constexpr double kSecondsPerGrassCandidate = 0.04e-6;
constexpr double kSecondsPerGrassInstance = 1.0e-6;

std::string gib(double bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f GiB", bytes / double(1ull << 30));
  return b;
}

// 965,007; 12.3 M.
std::string count(double n) {
  char b[32];
  if (n >= 1e7) {
    std::snprintf(b, sizeof b, "%.1f M", n / 1e6);
    return b;
  }
  std::snprintf(b, sizeof b, "%.0f", n);
  std::string s = b;
  for (int i = int(s.size()) - 3; i > 0; i -= 3)
    s.insert(std::size_t(i), ",");
  return s;
}

// The scene on a coarse grid: at most kEstimateCells a side, the image on it.
Scene coarseScene(const Scene& scene, const GeorefPlan& plan) {
  Scene c = scene;
  const geo::GridSpec& g = plan.demGrid;
  const double cell = std::max(g.cellM, std::max(g.widthM(), g.heightM()) / double(kEstimateCells));
  c.georeference.frame.cellM = cell;
  c.georeference.frame.extent = plan.extent;
  c.georeference.frame.imageOnDemGrid = true;
  c.texturing.cellM = cell;
  c.scatter.splatCellM = cell;
  return c;
}

} // namespace

namespace {
// The time model (docs/benchmarks.md): a fixed cost and one per unit of work.
double secondsOf(const Scene& scene, const BuildEstimate& e) {
  return kSecondsFixed + kSecondsPerDemCell * double(e.demCells) +
         kSecondsPerImagePixel * double(e.imagePixels) +
         kSecondsPerSplatTexelTexture * double(e.splatTexels) *
             double(scene.texturing.textures.size()) +
         kSecondsPerPlant * double(e.highCoverPlants) * scene.scatter.survivalIterations / 12.0 +
         kSecondsPerGrassCandidate * double(e.grassCandidates) +
         kSecondsPerGrassInstance * double(e.grassInstances);
}
} // namespace

BuildEstimate estimateBuild(const Scene& scene, const GeorefPlan& plan) {
  BuildEstimate e;
  const geo::GridSpec& g = plan.demGrid;
  e.demCells = g.cells();
  e.imagePixels = plan.imageGrid ? plan.imageGrid->cells() : 0;
  if (!scene.texturing.textures.empty())
    e.splatTexels = splatGrid(scene.texturing.cellM, g).cells();
  bool grass = false;
  for (const SpeciesSpec& sp : scene.scatter.species)
    grass = grass || !sp.def.highCover();
  if (grass)
    e.grassCandidates =
        std::size_t(g.widthM() / scene.scatter.grassCellM * g.heightM() / scene.scatter.grassCellM);
  e.plantsPerSpecies.assign(scene.scatter.species.size(), 0);

  if (!scene.scatter.species.empty()) {
    // The coarse run: every stage the weights read, as the build runs them.
    const Scene c = coarseScene(scene, plan);
    Georeferenced geo = Georeferencer(c.georeference).run();
    const auto classes = classifyImage(c.classify, geo);
    resolveDem(c.dem, geo, classes);
    const classify::Coast coast = reconstructCoastline(c.sea, geo, classes);
    const geo::GridSpec& cg = geo.elevationM.spec();
    for (std::size_t i = 0; i < coast.wet().values().size(); ++i)
      e.landKm2 += coast.wet().values()[i] ? 0.0 : cg.cellM * cg.cellM / 1e6;
    std::vector<scatter::WeightGrid> w = speciesWeights(c.scatter, geo, classes, coast);
    scatter::CoverField field;
    field.extent = cg;
    field.sea = &coast.wet();
    for (const auto& wg : w)
      field.weights.push_back(&wg);
    std::vector<scatter::SpeciesDef> defs;
    std::vector<int> high, grassSpecies;
    for (std::size_t i = 0; i < c.scatter.species.size(); ++i) {
      defs.push_back(c.scatter.species[i].def);
      (defs.back().highCover() ? high : grassSpecies).push_back(int(i));
    }
    const scatter::RegionGrid regions = scatter::RegionGrid::over(cg, c.scatter.regionM);
    scatter::CollisionSettings cs;
    cs.maxPlants = std::size_t(-1); // the estimate is what is checked
    if (!high.empty()) {
      const auto totals = scatter::speciesTargets(field, defs, high, regions, cs).speciesTotals();
      for (std::size_t k = 0; k < totals.size() && k < e.plantsPerSpecies.size(); ++k) {
        e.plantsPerSpecies[k] = totals[k];
        e.highCoverPlants += totals[k];
      }
    }
    // Grass: each candidate grows with probability min(1, density x its weights).
    if (!grassSpecies.empty()) {
      const double perCell = cg.cellM * cg.cellM / (c.scatter.grassCellM * c.scatter.grassCellM);
      std::vector<double> perSpecies(defs.size(), 0.0);
      for (int r = 0; r < cg.height; ++r)
        for (int col = 0; col < cg.width; ++col) {
          if (coast.wet()(col, r)) continue;
          const double x = cg.centreX(col), y = cg.centreY(r);
          double total = 0;
          for (int k : grassSpecies)
            total += field.weight(k, x, y);
          if (total <= 0) continue;
          const double grow = std::min(1.0, c.scatter.grassDensity * total) * perCell;
          for (int k : grassSpecies)
            perSpecies[std::size_t(k)] += grow * field.weight(k, x, y) / total;
        }
      for (int k : grassSpecies) {
        e.plantsPerSpecies[std::size_t(k)] = std::size_t(perSpecies[std::size_t(k)]);
        e.grassInstances += e.plantsPerSpecies[std::size_t(k)];
      }
    }
    e.coarse = true;
  }
  e.memoryBytes = gridBytes(scene, plan) + double(e.highCoverPlants) * kBytesPerPlant +
                  double(e.grassInstances) * kBytesPerGrass;
  e.seconds = secondsOf(scene, e);
  return e;
}

BuildEstimate estimatePart(const Scene& scene, const GeorefPlan& plan, const BuildEstimate& island,
                           double cellShare, double landShare) {
  auto part = [](std::size_t n, double share) {
    return std::size_t(std::llround(double(n) * share));
  };
  BuildEstimate e = island;
  e.demCells = part(island.demCells, cellShare);
  e.imagePixels = part(island.imagePixels, cellShare);
  e.splatTexels = part(island.splatTexels, cellShare);
  e.grassCandidates = part(island.grassCandidates, cellShare);
  e.landKm2 = island.landKm2 * landShare;
  e.highCoverPlants = part(island.highCoverPlants, landShare);
  e.grassInstances = part(island.grassInstances, landShare);
  for (std::size_t& n : e.plantsPerSpecies)
    n = part(n, landShare);
  e.memoryBytes = gridBytes(scene, plan) * cellShare + double(e.highCoverPlants) * kBytesPerPlant +
                  double(e.grassInstances) * kBytesPerGrass;
  e.seconds = secondsOf(scene, e);
  return e;
}

void checkBuildLimits(const Scene& scene, const GeorefPlan& plan, std::size_t budgetBytes) {
  checkSizes(scene, plan, budgetBytes); // the grids alone
  if (budgetBytes == 0) budgetBytes = physicalMemoryBytes();
  const std::string file = scene.file.filename().string();
  // Upper bounds: every species at its density over the whole grid, every
  // grass candidate grown. A scene within them needs no closer look.
  const geo::GridSpec& g = plan.demGrid;
  const double hectares = g.widthM() * g.heightM() / 1e4;
  double plantsBound = 0, grassBound = 0;
  for (const SpeciesSpec& sp : scene.scatter.species)
    if (sp.def.highCover())
      plantsBound += sp.def.densityPerHa * hectares;
    else
      grassBound = g.widthM() / scene.scatter.grassCellM * g.heightM() / scene.scatter.grassCellM;
  const double boundBytes =
      gridBytes(scene, plan) + plantsBound * kBytesPerPlant + grassBound * kBytesPerGrass;
  if (plantsBound <= double(scene.scatter.maxPlants) &&
      (budgetBytes == 0 || boundBytes <= double(budgetBytes)))
    return;

  const BuildEstimate e = estimateBuild(scene, plan);
  // The species asking for the most, for the message.
  std::size_t top = 0;
  bool any = false;
  for (std::size_t k = 0; k < e.plantsPerSpecies.size(); ++k)
    if (scene.scatter.species[k].def.highCover() &&
        (!any || e.plantsPerSpecies[k] > e.plantsPerSpecies[top]))
      top = k, any = true;
  const std::string topName =
      scene.scatter.species.empty() ? "" : scene.scatter.species[top].def.name;
  const std::string topKey =
      "species[" + std::to_string(top) + "].density_per_ha (" + topName + ": " +
      count(double(e.plantsPerSpecies.empty() ? 0 : e.plantsPerSpecies[top])) + ")";
  if (e.highCoverPlants > scene.scatter.maxPlants)
    throw InputError(file + " scatter.max_plants: the species ask for about " +
                     count(double(e.highCoverPlants)) + " high-cover plants on " +
                     count(e.landKm2) + " km² of land, over the limit of " +
                     count(double(scene.scatter.maxPlants)) + " (the most: " + topKey +
                     "); lower density_per_ha, narrow frame.extent_lonlat or raise the limit");
  if (budgetBytes && e.memoryBytes > double(budgetBytes)) {
    const bool plants =
        double(e.highCoverPlants) * kBytesPerPlant > double(e.grassInstances) * kBytesPerGrass;
    throw InputError(file + " " + (plants ? topKey : std::string("scatter.grass_cell_m")) +
                     ": the build would need about " + gib(e.memoryBytes) + " of memory (" +
                     count(double(e.highCoverPlants)) + " high-cover plants, " +
                     count(double(e.grassInstances)) + " grass), more than this machine's " +
                     gib(double(budgetBytes)) +
                     (plants ? "; lower the densities" : "; raise scatter.grass_cell_m") +
                     " or narrow frame.extent_lonlat");
  }
}

} // namespace macchia
