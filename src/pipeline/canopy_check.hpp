#pragma once
// Canopy cover: how much of each land cover's ground the plants' crowns hide,
// as drawn (issue 20: a maquis pixel should read as a thicket, not as bushes
// dotted on bare ground).
#include "classify/cover.hpp"
#include "geo/grid.hpp"
#include "scatter/plants.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace macchia {

struct CanopyShare {
  std::size_t pixels = 0;  // land pixels of the class map with this cover
  double areaM2 = 0;       // their area
  double coveredM2 = 0;    // of it, under at least one crown
  double fraction() const; // coveredM2 over areaM2 (0 without pixels)
};

// The union of the crowns (each species' model outline from above, scaled to
// the plant's crown radius and turned to its heading) rasterised at about
// 0.5 m — the class map's cell split into whole half metres — over the land
// pixels (sea 0 at their centres; outside the sea grid counts as sea) of each cover. Rocks are not
// canopy. `pixelCover` maps a class map value to its cover, or -1 for none (nodata). `outlines` has
// one entry per species (empty for grass). Parallel by class map rows; deterministic.
std::array<CanopyShare, classify::kCoverCount>
canopyByCover(const std::vector<scatter::Plant>& plants,
              const std::vector<scatter::SpeciesDef>& species,
              const std::vector<std::vector<std::array<float, 2>>>& outlines,
              const geo::Grid<std::uint8_t>& classMap, const std::vector<int>& pixelCover,
              const geo::Grid<std::uint8_t>& sea);

} // namespace macchia
