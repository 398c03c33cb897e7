#include "scatter/survival.hpp"

#include "scatter/collision_scatter.hpp"
#include "scatter/huge_pages.hpp"
#include "scatter/random.hpp"
#include "scatter/spatial_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace macchia::scatter {

namespace {
// A candidate as the simulation holds it: its viability (weight where it
// stands x size, kept up to date as it grows: the weight is sampled once in a
// plant's life, plants do not move) and the plant. One list holds the plants,
// then the seeds; it is sorted and thinned in place, so a candidate costs 24
// bytes and nothing else.
struct Entry {
  float viability; // infinite for rocks
  Plant plant;
};
static_assert(sizeof(Entry) == 24);

// Viability per unit weight: a large (old) plant wins.
double sizeFactor(const Plant& p, const SpeciesDef& s) {
  return 0.25 + 0.75 * double(p.radiusM) / s.radiusM;
}

template <class F> std::uint32_t bitsOf(F f) {
  std::uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}
// Highest viability first (non-negative floats order like their bits), then
// the oldest (standing plants before seeds), then a total order over the rest
// of what a candidate holds: entries that compare equal are the same bytes, so
// any sort, on any number of threads, gives one result.
bool before(const Entry& a, const Entry& b) {
  const std::uint32_t va = bitsOf(a.viability), vb = bitsOf(b.viability);
  if (va != vb) return va > vb;
  const Plant &p = a.plant, &q = b.plant;
  if (p.age != q.age) return p.age > q.age;
  const auto key = [](const Plant& r) {
    return std::array<std::uint64_t, 3>{std::uint64_t(bitsOf(r.x)) << 32 | bitsOf(r.y),
                                        std::uint64_t(bitsOf(r.radiusM)) << 32 | bitsOf(r.heightM),
                                        std::uint64_t(r.species) << 8 | r.rotation};
  };
  return key(p) < key(q);
}
// Seeds come from fixed runs of parents, so their order does not depend on
// the threads.
constexpr std::size_t kSeedChunk = 8192;
struct SeedCounts {
  std::size_t kept = 0, dropped = 0, offArea = 0, noRoom = 0;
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
                                    const SpeciesTargets& capacity,
                                    const SurvivalSettings& settings, std::uint64_t seed,
                                    SurvivalStats* stats) {
  double maxRadius = 0;
  for (const SpeciesDef& s : species)
    if (s.highCover()) maxRadius = std::max(maxRadius, s.radiusM);
  const auto dies = [&](const Plant& p) {
    const SpeciesDef& s = species[p.species];
    return s.kind != SpeciesKind::Rock && std::min(255, p.age + 1) > s.maxAge;
  };
  // The plants, then the seeds of an iteration.
  std::vector<Entry> pool;
  sized(pool, plants.size());
  tbb::parallel_for(std::size_t(0), plants.size(), [&](std::size_t i) {
    const Plant& p = plants[i];
    const SpeciesDef& s = species[p.species];
    pool[i] = {s.kind == SpeciesKind::Rock
                   ? std::numeric_limits<float>::infinity()
                   : float(field.weight(p.species, p.x, p.y) * sizeFactor(p, s)),
               p};
  });
  plants = std::vector<Plant>();
  std::vector<std::size_t> seedAt;
  std::vector<std::int32_t> free;
  std::vector<SeedCounts> counts;
  std::unique_ptr<SpatialGrid> grid;
  std::size_t gridCapacity = 0;
  SurvivalStats st;
  const std::size_t ns = std::size_t(capacity.speciesCount);
  if (capacity.perRegion.size() != std::size_t(regions.count()) * ns || ns < species.size())
    throw std::invalid_argument("simulateSurvival: capacity has no slot per region and species");
  // A plant's place: its region's slot for its species.
  const auto slotOf = [&](const Plant& p, double x, double y) {
    return std::size_t(regions.indexOf(x, y)) * ns + p.species;
  };
  // A start beyond a species' capacity keeps its first plants only: rocks,
  // which never seed, start at full density, and the roulette of the start
  // scatter does not keep each species to its own share.
  {
    std::vector<std::int32_t> left(capacity.perRegion.begin(), capacity.perRegion.end());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
      const Plant& p = pool[i].plant;
      std::int32_t& l = left[slotOf(p, p.x, p.y)];
      if (l <= 0) continue;
      --l;
      pool[kept++] = pool[i];
    }
    pool.resize(kept);
  }
  for (int it = 0; it < settings.iterations; ++it) {
    const std::size_t n = pool.size();
    // 1. Free places per region and species: capacity minus the plants that
    // live on (the old die). It only falls, so a seed landing where there is
    // none can never take root.
    free.assign(capacity.perRegion.begin(), capacity.perRegion.end());
    std::size_t existing = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!dies(pool[i].plant)) {
        const Plant& p = pool[i].plant;
        --free[slotOf(p, p.x, p.y)];
        ++existing;
      }
    // Accepted plants can be no more than the existing ones and the free places.
    std::size_t mostAccepted = existing;
    for (std::int32_t f : free)
      mostAccepted += std::size_t(std::max<std::int32_t>(0, f));

    // 2. Seeds from the plants as they were, in fixed chunks of plants (so the
    // order does not depend on the threads), each seed tested where it lands;
    // only the seeds that pass are kept. Each run of parents writes its seeds
    // after the plants, in a slot sized for all the seeds it can drop; the
    // slots are closed up after.
    const std::size_t runs = (n + kSeedChunk - 1) / kSeedChunk;
    seedAt.assign(runs + 1, n);
    for (std::size_t c = 0; c < runs; ++c) {
      std::size_t most = 0;
      for (std::size_t i = c * kSeedChunk; i < std::min(n, (c + 1) * kSeedChunk); ++i) {
        const Plant& p = pool[i].plant;
        const SpeciesDef& s = species[p.species];
        if (s.kind != SpeciesKind::Rock && p.age >= s.maturityAge)
          most += std::size_t(s.seedsPerIteration);
      }
      seedAt[c + 1] = seedAt[c] + most;
    }
    sized(pool, seedAt[runs]);
    counts.assign(runs, SeedCounts{});
    tbb::parallel_for(std::size_t(0), runs, [&](std::size_t c) {
      SeedCounts& out = counts[c];
      std::size_t at = seedAt[c];
      for (std::size_t i = c * kSeedChunk; i < std::min(n, (c + 1) * kSeedChunk); ++i) {
        const Plant& p = pool[i].plant;
        const SpeciesDef& s = species[p.species];
        if (s.kind == SpeciesKind::Rock || p.age < s.maturityAge) continue;
        // Keyed to the parent's place and sort, not its index in the pool: a
        // tile's pool holds other plants in another order (docs/tiling.md).
        Pcg32 rng(streamOf(seed, 0x5345454453ull /* SEEDS */, std::uint64_t(it), placeKey(p)));
        for (int k = 0; k < s.seedsPerIteration; ++k) {
          const double a = 2 * M_PI * rng.uniform(), r = s.seedRadiusM * std::sqrt(rng.uniform());
          const std::uint32_t bits = rng.next();
          const double x = p.x + r * std::cos(a), y = p.y + r * std::sin(a);
          ++out.dropped;
          if (!field.inside(x, y)) {
            ++out.offArea;
            continue;
          }
          if (free[slotOf(p, x, y)] <= 0) {
            ++out.noRoom;
            continue;
          }
          const double w = field.onLand(x, y) ? field.weight(p.species, x, y) : 0.0;
          if (w <= 0) {
            ++out.offArea;
            continue;
          }
          const Plant seedling =
              makePlant(s, p.species, x, y, std::max(0.05, s.growth) * s.radiusM, bits);
          pool[at++] = {float(w * sizeFactor(seedling, s)), seedling};
        }
      }
      out.kept = at - seedAt[c];
    });
    // 3. The plants age and grow in place; the old die.
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Entry e = pool[i];
      Plant& p = e.plant;
      const SpeciesDef& s = species[p.species];
      if (s.kind != SpeciesKind::Rock) {
        if (dies(p)) {
          ++st.diedOfAge;
          continue;
        }
        const double weight = e.viability / sizeFactor(p, s);
        p.age = std::uint8_t(std::min(255, p.age + 1));
        p.radiusM = float(std::min(s.radiusM, p.radiusM + s.growth * s.radiusM));
        e.viability = float(weight * sizeFactor(p, s));
      }
      pool[kept++] = e;
    }
    for (std::size_t c = 0; c < runs; ++c) {
      const SeedCounts& k = counts[c];
      st.seedsDropped += k.dropped;
      st.seedsOffArea += k.offArea;
      st.seedsWithoutRoom += k.noRoom;
      if (kept != seedAt[c]) // close up: the slot only moves down
        std::copy_n(pool.begin() + std::ptrdiff_t(seedAt[c]), k.kept,
                    pool.begin() + std::ptrdiff_t(kept));
      kept += k.kept;
    }
    pool.resize(kept);

    // 4. Competition, greedily by viability.
    tbb::parallel_sort(pool.begin(), pool.end(), before);
    if (!grid || gridCapacity < mostAccepted) {
      gridCapacity = mostAccepted + mostAccepted / 8;
      grid = std::make_unique<SpatialGrid>(field.extent, maxRadius, gridCapacity);
    } else {
      grid->clear();
    }
    // The winners close up in place, in viability order: deterministic, so
    // are the next iteration's streams.
    std::size_t winners = 0;
    for (std::size_t k = 0; k < pool.size(); ++k) {
      const Entry e = pool[k];
      const Plant& p = e.plant;
      const std::size_t slot = slotOf(p, p.x, p.y);
      // Standing plants are at least one iteration old (rocks do not age, but never seed).
      const bool isSeed = p.age == 0 && species[p.species].kind != SpeciesKind::Rock;
      if (isSeed && free[slot] <= 0) continue; // no room left here for its species
      if (grid->collides(p.x, p.y, p.radiusM)) {
        if (!isSeed) ++st.diedInCompetition;
        continue;
      }
      if (isSeed) --free[slot];
      pool[winners++] = e;
      grid->insert(p.x, p.y, p.radiusM);
    }
    pool.resize(winners);
  }
  if (stats) *stats = st;
  std::vector<Plant> out(pool.size());
  tbb::parallel_for(std::size_t(0), pool.size(), [&](std::size_t i) { out[i] = pool[i].plant; });
  return out;
}

} // namespace macchia::scatter
