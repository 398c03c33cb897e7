#include "scatter/survival.hpp"

#include "scatter/collision_scatter.hpp"
#include "scatter/random.hpp"
#include "scatter/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace macchia::scatter {

namespace {
struct Candidate {
  float viability;
  std::uint8_t isSeed;
  std::uint32_t index; // into the combined list
};
} // namespace

std::vector<Plant> simulateSurvival(const CoverField& field, const std::vector<SpeciesDef>& species,
                                    std::vector<Plant> plants, const RegionGrid& regions,
                                    const std::vector<std::size_t>& capacity,
                                    const SurvivalSettings& settings, std::uint64_t seed,
                                    SurvivalStats* stats) {
  double maxRadius = 0;
  int maxSeeds = 0;
  for (const SpeciesDef& s : species)
    if (s.highCover()) {
      maxRadius = std::max(maxRadius, s.radiusM);
      maxSeeds = std::max(maxSeeds, s.kind == SpeciesKind::Rock ? 0 : s.seedsPerIteration);
    }
  SurvivalStats st;
  for (int it = 0; it < settings.iterations; ++it) {
    const std::size_t n = plants.size();
    // 1. Seeds, into fixed slots per plant (then compacted in order).
    std::vector<Plant> seeds(n * std::size_t(maxSeeds));
    std::vector<std::uint8_t> seedOk(seeds.size(), 0);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
      const Plant& p = plants[i];
      const SpeciesDef& s = species[p.species];
      if (s.kind == SpeciesKind::Rock || p.age < s.maturityAge) return;
      Pcg32 rng(streamOf(seed, 0x5345454453ull /* SEEDS */, std::uint64_t(it), i));
      for (int k = 0; k < s.seedsPerIteration; ++k) {
        const double a = 2 * M_PI * rng.uniform(), r = s.seedRadiusM * std::sqrt(rng.uniform());
        const std::uint32_t bits = rng.next();
        const double x = p.x + r * std::cos(a), y = p.y + r * std::sin(a);
        const std::size_t slot = i * std::size_t(maxSeeds) + std::size_t(k);
        if (!field.inside(x, y) || !field.onLand(x, y) || field.weight(p.species, x, y) <= 0)
          continue;
        seeds[slot] = makePlant(s, p.species, x, y, std::max(0.05, s.growth) * s.radiusM, bits);
        seedOk[slot] = 1;
      }
    });
    std::size_t dropped = 0, kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const SpeciesDef& s = species[plants[i].species];
      if (s.kind != SpeciesKind::Rock && plants[i].age >= s.maturityAge)
        dropped += std::size_t(s.seedsPerIteration);
    }

    // 2. Age and grow; the old die.
    std::vector<Plant> all;
    all.reserve(n + seeds.size());
    for (Plant p : plants) {
      const SpeciesDef& s = species[p.species];
      if (s.kind != SpeciesKind::Rock) {
        p.age = std::uint8_t(std::min(255, p.age + 1));
        if (p.age > s.maxAge) {
          ++st.diedOfAge;
          continue;
        }
        p.radiusM = float(std::min(s.radiusM, p.radiusM + s.growth * s.radiusM));
      }
      all.push_back(p);
    }
    const std::size_t existing = all.size();
    for (std::size_t i = 0; i < seeds.size(); ++i)
      if (seedOk[i]) all.push_back(seeds[i]), ++kept;
    st.seedsDropped += dropped;
    st.seedsOffArea += dropped - kept;

    // 3. Competition, greedily by viability.
    std::vector<Candidate> order(all.size());
    tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
      const Plant& p = all[i];
      const SpeciesDef& s = species[p.species];
      const float v =
          s.kind == SpeciesKind::Rock
              ? std::numeric_limits<float>::infinity()
              : float(field.weight(p.species, p.x, p.y) * (0.25 + 0.75 * p.radiusM / s.radiusM));
      order[i] = {v, std::uint8_t(i >= existing), std::uint32_t(i)};
    });
    tbb::parallel_sort(order.begin(), order.end(), [&](const Candidate& a, const Candidate& b) {
      if (a.viability != b.viability) return a.viability > b.viability;
      if (all[a.index].age != all[b.index].age) return all[a.index].age > all[b.index].age;
      return a.index < b.index;
    });
    // Free places per region: capacity minus the plants already there.
    std::vector<std::int64_t> free(capacity.begin(), capacity.end());
    for (std::size_t i = 0; i < existing; ++i)
      --free[std::size_t(regions.indexOf(all[i].x, all[i].y))];
    std::vector<Plant> next;
    next.reserve(all.size());
    SpatialGrid grid(field.extent, maxRadius, all.size());
    for (const Candidate& c : order) {
      const Plant& p = all[c.index];
      const std::size_t region = std::size_t(regions.indexOf(p.x, p.y));
      if (c.isSeed && free[region] <= 0) continue; // no room left here
      if (grid.collides(next, p.x, p.y, p.radiusM)) {
        if (!c.isSeed) ++st.diedInCompetition;
        continue;
      }
      if (c.isSeed) --free[region];
      next.push_back(p);
      grid.insert(next, std::int32_t(next.size() - 1));
    }
    plants = std::move(next); // viability order: deterministic, so are the next streams
  }
  if (stats) *stats = st;
  return plants;
}

} // namespace macchia::scatter
