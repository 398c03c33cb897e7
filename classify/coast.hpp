#pragma once
#include "classify/hsv_classes.hpp"
#include "geo/contour.hpp"
#include "geo/grid.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace macchia::classify {

struct SeaSettings {
  double seaLevelM = 0.5;     // SRTM writes the sea as exactly 0 m
  double coastHeightM = 5.0;  // h_c: below it class factors count as 1
  double coastBlendM = 2.0;   // class influence ramps in over [h_c, h_c + blend]
  double minAreaM2 = 20000.0; // smaller islets and sea pockets merge into their surroundings
  double minImageShare = 0.2; // image must cover this share of a low area to decide it
  double waterShare = 0.5;    // ... and this share of it must be water for it to be sea
};

// The image's say about the sea: its class map (on its own grid) and which
// classes are water.
struct ImageWater {
  const geo::Grid<std::uint8_t>* classMap = nullptr;
  std::vector<bool> isWater; // per class index
};

// The class of the image pixel nearest a DEM cell's centre; kNoClass outside
// the image or where it has no data.
inline std::uint8_t classAtCell(const geo::Grid<std::uint8_t>& classMap, const geo::GridSpec& dem,
                                int col, int row) {
  const int ic = int(std::floor(classMap.spec().colOf(dem.centreX(col)) + 0.5));
  const int ir = int(std::floor(classMap.spec().rowOf(dem.centreY(row)) + 0.5));
  if (ic < 0 || ir < 0 || ic >= classMap.width() || ir >= classMap.height()) return kNoClass;
  return classMap(ic, ir);
}

// Inland water the DEM stage found (src/stages/lakes.hpp): lake k + 1 per
// cell, each at its own level; never sea.
struct LakeCells {
  const geo::Grid<std::uint16_t>* ids = nullptr; // 0: none; k + 1: levelsM[k]
  std::vector<double> levelsM;
};

// A lake's surface: its level and its shore, traced like the sea's on the DEM.
struct LakeShore {
  double levelM = 0.0;
  std::vector<geo::RegionPolygon> water; // rings round the water (holes: islands)
  double areaM2 = 0.0;
};

// One sea definition for every later stage.
//
// The rule: the low land is every DEM cell at or below sea_level_m, split into
// 8-connected areas. An area the image covers (at least minImageShare of it
// has image data) is sea when at least waterShare of its imaged cells are water
// classes; an area the image does not cover is sea when it touches the scene
// edge (open sea runs off the map). An area holding `knownSea` cells (DEM
// nodata resolved as sea) is sea whatever the image says. The image never turns
// DEM land into sea: the water surface sits at sea_level_m and must meet the
// terrain there. Lake cells are never sea.
struct Coast {
  geo::Grid<std::uint8_t> sea;          // DEM grid: 1 sea, 0 land
  geo::Grid<float> distanceToShoreM;    // > 0 on land, < 0 at sea
  geo::Grid<float> classInfluence;      // 0 at sea and below h_c, 1 above h_c + blend
  std::vector<geo::RegionPolygon> land; // shoreline rings, closed along the scene edge
  double coastLengthM = 0.0;            // ring length without the scene-edge parts
  double landAreaM2 = 0.0;              // area inside the rings
  double seaFraction = 0.0;             // sea cells / all cells
  std::size_t rings = 0;
  // Inland water: lake k + 1 per cell (empty when there is none), each lake's
  // shore, and every water cell (sea or lake; empty when there is no lake).
  geo::Grid<std::uint16_t> lakeIds;
  std::vector<LakeShore> lakes;
  geo::Grid<std::uint8_t> water;
  // Where nothing stands or grows: the sea, and the lakes.
  const geo::Grid<std::uint8_t>& wet() const { return water.empty() ? sea : water; }
};

Coast reconstructCoast(const geo::Grid<float>& elevationM, const std::optional<ImageWater>& image,
                       const SeaSettings& settings,
                       const geo::Grid<std::uint8_t>* knownSea = nullptr,
                       const LakeCells& lakes = {});

// The coast parts of a ring: runs of segments that are not on the scene edge.
std::vector<std::vector<geo::LocalXY>> coastParts(const geo::Ring& ring, const geo::GridSpec& grid);

} // namespace macchia::classify
