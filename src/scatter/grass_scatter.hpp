#pragma once
#include "scatter/cover_field.hpp"
#include "scatter/plants.hpp"

#include <cstdint>
#include <vector>

namespace macchia::scatter {

struct GrassSettings {
  double cellM = 2.0;   // the regular grid: one candidate per cell
  double density = 1.0; // scales the grass weights
};

// Jittered grid (the paper's details): one candidate at every cell centre,
// displaced uniformly inside its cell, then a roulette wheel over the grass
// species in proportion to their weights with a "no grass" share: with
// W = density * sum of the weights, grass grows with probability min(1, W) and
// species k with probability proportional to its weight. Nothing in the sea.
// Regions are independent seeded streams, run in parallel.
GrassField scatterGrass(const CoverField& field, const std::vector<int>& grassSpecies,
                        const RegionGrid& regions, const GrassSettings& settings,
                        std::uint64_t seed);

} // namespace macchia::scatter
