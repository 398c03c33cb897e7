#include "scatter/survival.hpp"

#include "scatter/collision_scatter.hpp"
#include "scatter/huge_pages.hpp"
#include "scatter/random.hpp"
#include "scatter/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace macchia::scatter {

namespace {
// Everything the ranking looks at, inline: the sort touches no other memory.
struct Candidate {
  float viability;
  std::uint8_t age, isSeed;
  std::uint32_t index; // into the combined list
};
// Buffers live across iterations: on a VM a fresh 100 MB allocation costs a
// page fault per 4 KB, more than the work done in it.
template <class T> void reserveLarge(std::vector<T>& v, std::size_t n) {
  if (v.capacity() >= n) return;
  std::vector<T> bigger;
  bigger.reserve(n + n / 4);
  adviseHugePages(bigger.data(), bigger.capacity() * sizeof(T));
  bigger.insert(bigger.end(), v.begin(), v.end());
  v.swap(bigger);
}
template <class T> void sized(std::vector<T>& v, std::size_t n) {
  reserveLarge(v, n);
  v.resize(n);
}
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
  // A plant's weight where it stands, sampled once in its life (plants do not move).
  std::vector<double> weight(plants.size()), allWeight;
  std::vector<Plant> all, next;
  std::vector<Candidate> order;
  std::unique_ptr<SpatialGrid> grid;
  std::size_t gridCapacity = 0;
  tbb::parallel_for(std::size_t(0), plants.size(), [&](std::size_t i) {
    weight[i] = field.weight(plants[i].species, plants[i].x, plants[i].y);
  });
  SurvivalStats st;
  for (int it = 0; it < settings.iterations; ++it) {
    const std::size_t n = plants.size();
    // 1. Age and grow; the old die.
    all.clear();
    allWeight.clear();
    reserveLarge(all, n);
    reserveLarge(allWeight, n);
    for (std::size_t i = 0; i < n; ++i) {
      Plant p = plants[i];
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
      allWeight.push_back(weight[i]);
    }
    const std::size_t existing = all.size();
    // Free places per region: capacity minus the plants already there. It only
    // falls, so a seed landing where there is none can never take root.
    std::vector<std::int64_t> free(capacity.begin(), capacity.end());
    for (std::size_t i = 0; i < existing; ++i)
      --free[std::size_t(regions.indexOf(all[i].x, all[i].y))];

    // Accepted plants can be no more than the existing ones and the free places.
    std::size_t mostAccepted = existing;
    for (std::int64_t f : free)
      mostAccepted += std::size_t(std::max<std::int64_t>(0, f));

    // 2. Seeds from the plants as they were, in fixed chunks of plants (so the
    // order does not depend on the threads), each seed tested where it lands;
    // only the seeds that pass are kept.
    constexpr std::size_t kChunk = 8192;
    struct Chunk {
      std::vector<Plant> seeds;
      std::vector<double> weight;
      std::size_t dropped = 0, offArea = 0, noRoom = 0;
    };
    std::vector<Chunk> chunks((n + kChunk - 1) / kChunk);
    tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t c) {
      Chunk& out = chunks[c];
      for (std::size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
        const Plant& p = plants[i];
        const SpeciesDef& s = species[p.species];
        if (s.kind == SpeciesKind::Rock || p.age < s.maturityAge) continue;
        Pcg32 rng(streamOf(seed, 0x5345454453ull /* SEEDS */, std::uint64_t(it), i));
        for (int k = 0; k < s.seedsPerIteration; ++k) {
          const double a = 2 * M_PI * rng.uniform(), r = s.seedRadiusM * std::sqrt(rng.uniform());
          const std::uint32_t bits = rng.next();
          const double x = p.x + r * std::cos(a), y = p.y + r * std::sin(a);
          ++out.dropped;
          if (!field.inside(x, y)) {
            ++out.offArea;
            continue;
          }
          if (free[std::size_t(regions.indexOf(x, y))] <= 0) {
            ++out.noRoom;
            continue;
          }
          const double w = field.onLand(x, y) ? field.weight(p.species, x, y) : 0.0;
          if (w <= 0) {
            ++out.offArea;
            continue;
          }
          out.seeds.push_back(
              makePlant(s, p.species, x, y, std::max(0.05, s.growth) * s.radiusM, bits));
          out.weight.push_back(w);
        }
      }
    });
    std::size_t kept = existing;
    for (const Chunk& c : chunks)
      kept += c.seeds.size();
    reserveLarge(all, kept); // no doubling reallocation on the way
    reserveLarge(allWeight, kept);
    for (Chunk& c : chunks) {
      st.seedsDropped += c.dropped;
      st.seedsOffArea += c.offArea;
      st.seedsWithoutRoom += c.noRoom;
      all.insert(all.end(), c.seeds.begin(), c.seeds.end());
      allWeight.insert(allWeight.end(), c.weight.begin(), c.weight.end());
      c = Chunk();
    }

    // 3. Competition, greedily by viability.
    sized(order, all.size());
    tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
      const Plant& p = all[i];
      const SpeciesDef& s = species[p.species];
      const float v = s.kind == SpeciesKind::Rock
                          ? std::numeric_limits<float>::infinity()
                          : float(allWeight[i] * (0.25 + 0.75 * p.radiusM / s.radiusM));
      order[i] = {v, p.age, std::uint8_t(i >= existing), std::uint32_t(i)};
    });
    tbb::parallel_sort(order.begin(), order.end(), [](const Candidate& a, const Candidate& b) {
      if (a.viability != b.viability) return a.viability > b.viability;
      if (a.age != b.age) return a.age > b.age;
      return a.index < b.index;
    });
    next.clear();
    reserveLarge(next, mostAccepted);
    weight.clear();
    if (!grid || gridCapacity < mostAccepted) {
      gridCapacity = mostAccepted + mostAccepted / 8;
      grid = std::make_unique<SpatialGrid>(field.extent, maxRadius, gridCapacity);
    } else {
      grid->clear();
    }
    for (const Candidate& c : order) {
      const Plant& p = all[c.index];
      const std::size_t region = std::size_t(regions.indexOf(p.x, p.y));
      if (c.isSeed && free[region] <= 0) continue; // no room left here
      if (grid->collides(p.x, p.y, p.radiusM)) {
        if (!c.isSeed) ++st.diedInCompetition;
        continue;
      }
      if (c.isSeed) --free[region];
      next.push_back(p);
      weight.push_back(allWeight[c.index]);
      grid->insert(next, std::int32_t(next.size() - 1));
    }
    plants.swap(next); // viability order: deterministic, so are the next streams
  }
  if (stats) *stats = st;
  return plants;
}

} // namespace macchia::scatter
