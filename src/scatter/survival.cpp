#include "scatter/survival.hpp"

#include "scatter/collision_scatter.hpp"
#include "scatter/huge_pages.hpp"
#include "scatter/random.hpp"
#include "scatter/spatial_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace macchia::scatter {

namespace {
// The ranking in one integer: viability (non-negative, so its float bits
// order like it; inverted, highest first), then age (oldest first); ties go to
// the earlier index. One integer compare instead of three.
struct Candidate {
  std::uint64_t rank;
  std::uint32_t index; // into the combined list
  static Candidate make(float viability, std::uint8_t age, std::uint32_t index) {
    std::uint32_t bits;
    std::memcpy(&bits, &viability, sizeof bits);
    return {std::uint64_t(~bits) << 8 | std::uint64_t(255 - age), index};
  }
  bool operator<(const Candidate& o) const {
    return rank != o.rank ? rank < o.rank : index < o.index;
  }
};
// What the greedy pass reads of a candidate, in viability order: written over
// the sorted ranking in place (both are 16 bytes), so it costs no memory.
struct Disc {
  float x, y, r;
  std::uint32_t index; // into the combined list
};
union Entry {
  Candidate rank;
  Disc disc;
};
static_assert(sizeof(Entry) == sizeof(Candidate) && sizeof(Disc) == sizeof(Candidate));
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
  std::vector<Entry> order;
  std::vector<std::size_t> seedAt;
  std::vector<SeedCounts> counts;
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
    // Each run of parents writes its seeds straight into the combined list,
    // in a slot sized for all the seeds it can drop; the slots are closed up
    // after. (Buffers that live across iterations cost no page faults.)
    const std::size_t runs = (n + kSeedChunk - 1) / kSeedChunk;
    seedAt.assign(runs + 1, existing);
    for (std::size_t c = 0; c < runs; ++c) {
      std::size_t most = 0;
      for (std::size_t i = c * kSeedChunk; i < std::min(n, (c + 1) * kSeedChunk); ++i) {
        const SpeciesDef& s = species[plants[i].species];
        if (s.kind != SpeciesKind::Rock && plants[i].age >= s.maturityAge)
          most += std::size_t(s.seedsPerIteration);
      }
      seedAt[c + 1] = seedAt[c] + most;
    }
    sized(all, seedAt[runs]);
    sized(allWeight, seedAt[runs]);
    counts.assign(runs, SeedCounts{});
    tbb::parallel_for(std::size_t(0), runs, [&](std::size_t c) {
      SeedCounts& out = counts[c];
      std::size_t at = seedAt[c];
      for (std::size_t i = c * kSeedChunk; i < std::min(n, (c + 1) * kSeedChunk); ++i) {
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
          all[at] = makePlant(s, p.species, x, y, std::max(0.05, s.growth) * s.radiusM, bits);
          allWeight[at++] = w;
        }
      }
      out.kept = at - seedAt[c];
    });
    std::size_t kept = existing;
    for (std::size_t c = 0; c < runs; ++c) {
      const SeedCounts& k = counts[c];
      st.seedsDropped += k.dropped;
      st.seedsOffArea += k.offArea;
      st.seedsWithoutRoom += k.noRoom;
      if (kept != seedAt[c]) { // close up: the slot only moves down
        std::copy_n(all.begin() + std::ptrdiff_t(seedAt[c]), k.kept,
                    all.begin() + std::ptrdiff_t(kept));
        std::copy_n(allWeight.begin() + std::ptrdiff_t(seedAt[c]), k.kept,
                    allWeight.begin() + std::ptrdiff_t(kept));
      }
      kept += k.kept;
    }
    all.resize(kept);
    allWeight.resize(kept);

    // 3. Competition, greedily by viability.
    sized(order, all.size());
    tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
      const Plant& p = all[i];
      const SpeciesDef& s = species[p.species];
      const float v = s.kind == SpeciesKind::Rock
                          ? std::numeric_limits<float>::infinity()
                          : float(allWeight[i] * (0.25 + 0.75 * p.radiusM / s.radiusM));
      order[i].rank = Candidate::make(v, p.age, std::uint32_t(i));
    });
    tbb::parallel_sort(order.begin(), order.end(),
                       [](const Entry& a, const Entry& b) { return a.rank < b.rank; });
    next.clear();
    reserveLarge(next, mostAccepted);
    weight.clear();
    if (!grid || gridCapacity < mostAccepted) {
      gridCapacity = mostAccepted + mostAccepted / 8;
      grid = std::make_unique<SpatialGrid>(field.extent, maxRadius, gridCapacity);
    } else {
      grid->clear();
    }
    // The greedy pass is serial: gather what it reads into viability order in
    // parallel first, so it streams through memory instead of missing the
    // cache once per candidate.
    tbb::parallel_for(std::size_t(0), order.size(), [&](std::size_t k) {
      const std::uint32_t index = order[k].rank.index;
      const Plant& p = all[index];
      order[k].disc = {p.x, p.y, p.radiusM, index};
    });
    for (const Entry& e : order) {
      const Disc& d = e.disc;
      const bool isSeed = d.index >= existing;
      const std::size_t region = std::size_t(regions.indexOf(d.x, d.y));
      if (isSeed && free[region] <= 0) continue; // no room left here
      if (grid->collides(d.x, d.y, d.r)) {
        if (!isSeed) ++st.diedInCompetition;
        continue;
      }
      if (isSeed) --free[region];
      next.push_back(all[d.index]);
      weight.push_back(allWeight[d.index]);
      grid->insert(d.x, d.y, d.r);
    }
    plants.swap(next); // viability order: deterministic, so are the next streams
  }
  if (stats) *stats = st;
  return plants;
}

} // namespace macchia::scatter
