#pragma once
#include "scatter/collision_scatter.hpp"
#include "scatter/cover_field.hpp"
#include "scatter/plants.hpp"

#include <cstdint>
#include <vector>

namespace macchia::scatter {

struct SurvivalSettings {
  int iterations = 12;
};

struct SurvivalStats {
  std::size_t seedsDropped = 0, seedsOffArea = 0, seedsWithoutRoom = 0, diedInCompetition = 0,
              diedOfAge = 0;
};

// The survival (ecosystem) simulation after Lane & Prusinkiewicz (2002) and
// Deussen et al. (1998). Each iteration:
//  1. every plant at or past its maturity age drops seeds_per_iteration seeds at
//     uniform random points within its seeding radius; a seed off the terrain,
//     in a region with no free place left, in the sea, or where its species'
//     weight is 0 is removed;
//  2. every plant ages by one and grows by `growth` of its full radius; plants
//     past their maximum age die (computed first: it sets the free places);
//  3. competition: plants that overlap (by current radius) fight, and the less
//     viable dies. Viability = weight at the plant's spot x (0.25 + 0.75 x
//     radius / full radius): a strong spot and a large (old) plant win; ties
//     go to the older plant, then to a standing plant over a seed, then by
//     position (a total order, so the result does not depend on the sort). Resolved greedily in
//     order of viability, so no two plants overlap afterwards. Resources are
//     finite: a region holds at most its carrying capacity (the density the
//     weights ask for, as for the collision scatter), so seedlings take only
//     the places free there, the most viable first. Capacity is per species:
//     each species' density_per_ha is what stands at the end, where seeds
//     reach and room allows.
// Rocks do not seed, grow, age or lose. Same-species groves emerge because
// seeds fall near their parent. Seeding is parallel with a stream per
// (iteration, plant); the result does not depend on the thread count.
std::vector<Plant> simulateSurvival(const CoverField& field, const std::vector<SpeciesDef>& species,
                                    std::vector<Plant> plants, const RegionGrid& regions,
                                    const SpeciesTargets& capacity,
                                    const SurvivalSettings& settings, std::uint64_t seed,
                                    SurvivalStats* stats = nullptr);

} // namespace macchia::scatter
