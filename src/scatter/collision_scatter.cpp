#include "scatter/collision_scatter.hpp"

#include "geo/error.hpp"
#include "scatter/huge_pages.hpp"
#include "scatter/random.hpp"
#include "scatter/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace macchia::scatter {

Plant makePlant(const SpeciesDef& s, int speciesIndex, double x, double y, double radiusM,
                std::uint32_t bits) {
  Plant p;
  p.x = float(x);
  p.y = float(y);
  p.radiusM = float(radiusM);
  p.species = std::uint16_t(speciesIndex);
  p.heightM = float(s.heightMinM + (s.heightMaxM - s.heightMinM) * ((bits & 0xFFFF) / 65535.0));
  p.rotation = std::uint8_t(bits >> 24);
  return p;
}

std::vector<std::size_t> SpeciesTargets::regionTotals() const {
  const std::size_t n = speciesCount > 0 ? perRegion.size() / std::size_t(speciesCount) : 0;
  std::vector<std::size_t> out(n, 0);
  for (std::size_t i = 0; i < perRegion.size(); ++i)
    out[i / std::size_t(speciesCount)] += perRegion[i];
  return out;
}

std::vector<std::size_t> SpeciesTargets::speciesTotals() const {
  std::vector<std::size_t> out(std::size_t(std::max(0, speciesCount)), 0);
  for (std::size_t i = 0; i < perRegion.size(); ++i)
    out[i % std::size_t(speciesCount)] += perRegion[i];
  return out;
}

SpeciesTargets speciesTargets(const CoverField& field, const std::vector<SpeciesDef>& species,
                              const std::vector<int>& high, const RegionGrid& regions,
                              const CollisionSettings& settings) {
  const std::size_t ns = species.size(), nr = std::size_t(regions.count());
  std::vector<double> want(nr * ns, 0.0);
  if (!high.empty()) {
    std::vector<double> perM2(ns, 0.0);
    for (int q : high)
      perM2[std::size_t(q)] = species[std::size_t(q)].densityPerHa * settings.densityScale / 1e4;
    const geo::GridSpec& wg = field.weights[std::size_t(high[0])]->spec();
    const double cellM2 = wg.cellM * wg.cellM;
    for (int r = 0; r < wg.height; ++r) {
      // A tile's field may reach past its regions: cells outside them count for none.
      const int rowAt = regions.windowIndexOf(regions.x0(0) + 0.5 * regions.regionM, wg.centreY(r));
      if (rowAt < 0) continue;
      const int row = rowAt / regions.cols;
      for (int c = 0; c < wg.width; ++c) {
        const double x = wg.centreX(c), y = wg.centreY(r);
        if (!field.inside(x, y) || !field.onLand(x, y)) continue;
        const int col = std::clamp(int(std::floor((x - regions.xMinM) / regions.regionM)), 0,
                                   (regions.islandCols ? regions.islandCols : regions.cols) - 1) -
                        regions.col0;
        if (col < 0 || col >= regions.cols) continue;
        double* at = &want[std::size_t(row * regions.cols + col) * ns];
        for (int q : high)
          at[q] += (*field.weights[std::size_t(q)])(c, r) * perM2[std::size_t(q)] * cellM2;
      }
    }
  }
  SpeciesTargets out;
  out.speciesCount = int(ns);
  out.perRegion.assign(nr * ns, 0);
  // Each region's own integral, rounded up with the probability of its
  // fraction (a draw keyed to the region's place on the island and the
  // species): unbiased, so a sparse species is not rounded away region by
  // region, and local, so a tile's regions get the island's targets.
  for (std::size_t r = 0; r < nr; ++r)
    for (std::size_t q = 0; q < ns; ++q) {
      const double v = want[r * ns + q];
      if (!(v > 0)) continue;
      const double whole = std::floor(v);
      const double u = double(streamOf(settings.targetSeed, 0x544152474554ull /* TARGET */,
                                       regions.islandIndex(int(r)), q) >>
                              11) *
                       0x1.0p-53;
      out.perRegion[r * ns + q] =
          std::uint32_t(std::min(whole + (u < v - whole ? 1.0 : 0.0), 4.0e9));
    }
  return out;
}

std::vector<std::size_t> regionTargets(const CoverField& field,
                                       const std::vector<SpeciesDef>& species,
                                       const std::vector<int>& high, const RegionGrid& regions,
                                       const CollisionSettings& settings) {
  return speciesTargets(field, species, high, regions, settings).regionTotals();
}

std::vector<Plant> scatterHighCover(const CoverField& field, const std::vector<SpeciesDef>& species,
                                    const std::vector<int>& high, const RegionGrid& regions,
                                    const CollisionSettings& s, std::uint64_t seed,
                                    CollisionStats* stats) {
  std::vector<Plant> none;
  if (high.empty()) return none;
  const int k = int(high.size());
  double maxRadius = 0, lambdaMax = 0; // plants per m²
  std::vector<double> density(static_cast<std::size_t>(k));
  for (int q = 0; q < k; ++q) {
    const SpeciesDef& d = species[std::size_t(high[q])];
    maxRadius = std::max(maxRadius, d.radiusM);
    density[q] = d.densityPerHa * s.densityScale / 1e4;
    lambdaMax += density[q];
  }
  if (lambdaMax <= 0) return none;
  const geo::GridSpec& e = field.extent;

  const std::vector<std::size_t> want = regionTargets(field, species, high, regions, s);
  std::vector<std::size_t> base(std::size_t(regions.count()) + 1, 0);
  for (int i = 0; i < regions.count(); ++i)
    base[std::size_t(i) + 1] = base[std::size_t(i)] + want[std::size_t(i)];
  if (base.back() > s.maxPlants)
    throw InputError("scatter: the species densities ask for " + std::to_string(base.back()) +
                     " high-cover plants, over scatter.max_plants = " +
                     std::to_string(s.maxPlants) + "; lower density_per_ha or raise the limit");

  std::vector<Plant> plants;
  assignLarge(plants, base.back(), Plant{});
  std::vector<std::size_t> placed(std::size_t(regions.count()), 0), attempts(placed),
      collided(placed);
  SpatialGrid grid(e, maxRadius, plants.size());

  auto runRegion = [&](int region) {
    const int rc = region % regions.cols, rr = region / regions.cols;
    // Clipped to the island, not to this field's extent: a tile's regions have
    // the island's bounds to the last bit.
    const double x0 = regions.clippedX0(rc), x1 = regions.clippedX1(rc);
    const double y1 = regions.clippedY1(rr), y0 = regions.clippedY0(rr);
    const std::size_t goal = want[std::size_t(region)];
    if (goal == 0 || x1 <= x0 || y1 <= y0) return;
    const auto budget =
        std::size_t(std::ceil(s.attemptsPerPlant * lambdaMax * (x1 - x0) * (y1 - y0))) + 16;
    Pcg32 rng(streamOf(seed, 0x48494748ull /* HIGH */, regions.islandIndex(region)));
    std::vector<double> w(static_cast<std::size_t>(k));
    std::size_t n = 0, a = 0, c = 0;
    for (; a < budget && n < goal; ++a) {
      const double x = rng.uniform(x0, x1), y = rng.uniform(y0, y1);
      if (!field.onLand(x, y)) continue;
      double lambda = 0;
      for (int q = 0; q < k; ++q)
        lambda += (w[q] = field.weight(high[q], x, y) * density[q]);
      // Thinning: keep the spot with probability λ / Λ (no draw when it is 1).
      if (lambda < lambdaMax && !(rng.uniform() * lambdaMax < lambda)) continue;
      // Roulette with removal: a sort that does not fit leaves the wheel.
      double pick = rng.uniform() * lambda;
      while (lambda > 0) {
        int chosen = -1;
        double acc = 0;
        for (int q = 0; q < k; ++q) {
          acc += w[q];
          if (w[q] > 0 && pick < acc) {
            chosen = q;
            break;
          }
        }
        if (chosen < 0) break;
        const SpeciesDef& d = species[std::size_t(high[chosen])];
        if (!grid.collides(x, y, d.radiusM)) {
          const std::size_t idx = base[std::size_t(region)] + n++;
          plants[idx] = makePlant(d, high[chosen], x, y, d.radiusM, rng.next());
          grid.insert(plants[idx].x, plants[idx].y, plants[idx].radiusM);
          break;
        }
        ++c;
        lambda -= w[chosen];
        w[chosen] = 0;
        pick = rng.uniform() * lambda;
      }
    }
    placed[std::size_t(region)] = n;
    attempts[std::size_t(region)] = a;
    collided[std::size_t(region)] = c;
  };

  // Four passes; within a pass no two regions touch, so they run in parallel.
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<int> list;
    for (int r = 0; r < regions.rows; ++r)
      for (int c = 0; c < regions.cols; ++c)
        if (((regions.row0 + r) % 2) * 2 + ((regions.col0 + c) % 2) == pass)
          list.push_back(r * regions.cols + c);
    tbb::parallel_for(std::size_t(0), list.size(), [&](std::size_t i) { runRegion(list[i]); });
  }

  // Compact in place: region order, then placement order.
  std::size_t end = 0;
  for (int r = 0; r < regions.count(); ++r) {
    const auto from = plants.begin() + std::ptrdiff_t(base[std::size_t(r)]);
    std::move(from, from + std::ptrdiff_t(placed[std::size_t(r)]),
              plants.begin() + std::ptrdiff_t(end));
    end += placed[std::size_t(r)];
  }
  plants.resize(end);
  plants.shrink_to_fit();
  std::vector<Plant> out = std::move(plants);
  if (stats) {
    stats->target = base.back();
    stats->placed = out.size();
    for (int r = 0; r < regions.count(); ++r) {
      stats->attempts += attempts[std::size_t(r)];
      stats->rejectedByCollision += collided[std::size_t(r)];
    }
  }
  return out;
}

} // namespace macchia::scatter
