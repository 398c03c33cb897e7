#pragma once
// Crops in rows (issue 37): olive groves and orchards as trees in rows,
// vineyards as rows of vines. Each field (a connected patch of a crops class
// on the class map, 8-connected) takes rows along its long axis (OpenCV's
// smallest enclosing rectangle of its pixels), row_m apart and a plant every
// spacing_m along a row, inset half a step from the field's edge; a plant
// stands where its point falls on the field's own pixels. The scatter's own
// high cover on any crops class is cleared first: a grove is planted, not
// seeded. Deterministic: heights and headings hash each plant's position.
#include "geo/grid.hpp"
#include "scatter/plants.hpp"

#include <cstdint>
#include <vector>

namespace macchia::scatter {

struct CropRows {
  int classIndex = -1, species = -1;
  double rowM = 7, spacingM = 6;
};

struct CropRowStats {
  int classIndex = -1;
  std::uint64_t fields = 0, rows = 0, plants = 0;
};

struct CropRowsResult {
  std::vector<CropRowStats> perClass; // as `crops` lists them
  std::uint64_t cleared = 0;          // the scatter's plants taken off crop land
};

// `isCrops[k]`: class k is of cover crops (its high cover is cleared).
CropRowsResult placeCropRows(std::vector<Plant>& plants, const geo::Grid<std::uint8_t>& classMap,
                             const std::vector<bool>& isCrops, const std::vector<CropRows>& crops,
                             const std::vector<SpeciesDef>& species, std::uint64_t seed);

} // namespace macchia::scatter
