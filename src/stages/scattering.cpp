#include "stages/scattering.hpp"

#include "scatter/grass_scatter.hpp"
#include "stages/texturing.hpp"
#include "weights/weighting.hpp"

#include <chrono>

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

std::vector<scatter::WeightGrid> speciesWeights(const ScatterOptions& options,
                                                const Georeferenced& geo,
                                                const std::optional<Classification>& classes,
                                                const classify::Coast& coast) {
  std::vector<weights::WeightSpec> specs;
  for (const SpeciesSpec& s : options.species)
    specs.push_back(s.weights);
  const weights::Parameters params(parameterInputs(geo, classes, coast));
  std::vector<scatter::WeightGrid> out;
  weights::streamObjectGrids(specs, params, splatGrid(options.splatCellM, geo.elevationM.spec()),
                             [&](std::size_t, geo::Grid<float>&& g) {
                               out.push_back(scatter::WeightGrid::from(g));
                               g = geo::Grid<float>();
                             });
  return out;
}

std::optional<Scattering> scatterCover(const ScatterOptions& options, const Georeferenced& geo,
                                       const std::optional<Classification>& classes,
                                       const classify::Coast& coast) {
  if (options.species.empty()) return std::nullopt;
  std::vector<scatter::WeightGrid> w = speciesWeights(options, geo, classes, coast);
  scatter::CoverField field;
  field.extent = geo.elevationM.spec();
  field.sea = &coast.sea;
  const geo::DemSurface surface(geo.elevationM, options.seaLevelM, &coast.distanceToShoreM);
  field.surface = &surface;
  for (const auto& g : w)
    field.weights.push_back(&g);
  std::vector<scatter::SpeciesDef> defs;
  std::vector<int> grass, high;
  for (std::size_t i = 0; i < options.species.size(); ++i) {
    defs.push_back(options.species[i].def);
    (defs.back().highCover() ? high : grass).push_back(int(i));
  }
  const auto& sc = options;
  const scatter::RegionGrid regions = scatter::RegionGrid::over(field.extent, sc.regionM);
  const std::uint64_t seed = geo::mix64(options.seed ^ 0x53434154544552ull); // "SCATTER"

  Scattering out;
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
  if (sc.survival) {
    t = std::chrono::steady_clock::now();
    scatter::CollisionSettings startSettings = cs;
    startSettings.densityScale = sc.survivalStart;
    auto start =
        scatter::scatterHighCover(field, defs, high, regions, startSettings, geo::mix64(seed + 1));
    // Start from a population of mixed ages, as in a grown landscape.
    for (std::size_t i = 0; i < start.size(); ++i) {
      const auto& d = defs[start[i].species];
      start[i].age =
          std::uint8_t((geo::mix64(seed ^ i) % std::uint64_t(std::max(1, d.maxAge / 2))));
    }
    const auto capacity = scatter::regionTargets(field, defs, high, regions, 1.0);
    out.plants = scatter::simulateSurvival(field, defs, std::move(start), regions, capacity,
                                           {sc.survivalIterations}, geo::mix64(seed + 2),
                                           &out.survivalStats);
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
  if (!sc.survival) out.plants = out.collisionOnly;
  return out;
}

} // namespace macchia
