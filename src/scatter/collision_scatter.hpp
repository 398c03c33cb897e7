#pragma once
#include "scatter/cover_field.hpp"
#include "scatter/plants.hpp"

#include <cstdint>
#include <vector>

namespace macchia::scatter {

struct CollisionSettings {
  double densityScale = 1.0;     // scales every species' density (the survival run starts sparse)
  double attemptsPerPlant = 4.0; // budget: attempts per plant the region could hold at most
  std::size_t maxPlants = 20'000'000;
  std::uint64_t targetSeed = 0; // the draws that round each region's targets
};

struct CollisionStats {
  std::size_t target = 0, placed = 0, attempts = 0, rejectedByCollision = 0;
};

// Random placement with collision detection (the paper's high cover): random
// positions; a spot is taken with probability λ(p) / Λ, where λ(p) is the sum
// over species of weight x density and Λ its most; the sort is chosen by
// roulette wheel in proportion to weight x density; a sort that does not fit
// without overlapping (by radius) is removed from consideration and the next is
// tried. A region stops when its target (the integral of λ over it) is placed or
// its attempt budget is spent. Regions run in four passes of non-adjacent
// regions, in parallel: collisions hold across region borders and the result
// does not depend on the thread count.
std::vector<Plant> scatterHighCover(const CoverField& field, const std::vector<SpeciesDef>& species,
                                    const std::vector<int>& highSpecies, const RegionGrid& regions,
                                    const CollisionSettings& settings, std::uint64_t seed,
                                    CollisionStats* stats = nullptr);

// The number of plants of each species each region should hold: its weight x
// density integrated over the region's land (the survival run's carrying
// capacity, and with it what density_per_ha means: the density at the end of
// the simulation). Each region's fraction is rounded up with its own
// probability (a draw keyed to the region's place on the island): a sparse
// species keeps its integral on average, and a region's target does not depend
// on any other region, so a tile computes the island's targets for its own.
struct SpeciesTargets {
  int speciesCount = 0;                 // per region: one slot per scene species
  std::vector<std::uint32_t> perRegion; // [region * speciesCount + species]
  std::uint32_t at(int region, int species) const {
    return perRegion[std::size_t(region) * std::size_t(speciesCount) + std::size_t(species)];
  }
  std::vector<std::size_t> regionTotals() const;
  std::vector<std::size_t> speciesTotals() const;
};
SpeciesTargets speciesTargets(const CoverField& field, const std::vector<SpeciesDef>& species,
                              const std::vector<int>& highSpecies, const RegionGrid& regions,
                              const CollisionSettings& settings);

// The number of plants each region should hold (the collision scatter's
// targets): the sum over species of speciesTargets.
std::vector<std::size_t> regionTargets(const CoverField& field,
                                       const std::vector<SpeciesDef>& species,
                                       const std::vector<int>& highSpecies,
                                       const RegionGrid& regions,
                                       const CollisionSettings& settings);

// Draws the full-grown height and rotation of a new plant.
Plant makePlant(const SpeciesDef& s, int speciesIndex, double x, double y, double radiusM,
                std::uint32_t bits);

} // namespace macchia::scatter
