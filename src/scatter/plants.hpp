#pragma once
// Terrain cover as compact instances: local metres, species index, a few bytes
// more. Lat/lon are derived on export.
#include "geo/grid.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace macchia::scatter {

enum class SpeciesKind : std::uint8_t { Grass, Shrub, Tree, Rock };

struct SpeciesDef {
  std::string name;
  SpeciesKind kind = SpeciesKind::Shrub;
  double radiusM = 1.0; // collision radius at full size (high cover)
  // Crown radius range at full size, as drawn (0: the collision radius). The
  // crown may be wider than the collision disc: crowns overlap, stems do not.
  double crownMinM = 0, crownMaxM = 0;
  double heightMinM = 0.5, heightMaxM = 1.0;
  double densityPerHa = 100.0; // high cover: plants per hectare where the weight is 1
  double seedRadiusM = 5.0;    // survival: seeds fall within this distance
  int seedsPerIteration = 2;
  int maturityAge = 2;                  // seeds from this age on
  int maxAge = 40;                      // dies after this many iterations
  double growth = 0.1;                  // share of full size gained per iteration
  std::array<std::uint8_t, 3> colour{}; // scatter plots and legends
  bool highCover() const { return kind != SpeciesKind::Grass; }
  double crownMin() const { return crownMinM > 0 ? crownMinM : radiusM; }
  double crownMax() const { return crownMaxM > 0 ? crownMaxM : radiusM; }
  double crownMean() const { return 0.5 * (crownMin() + crownMax()); }
};

// A high-cover plant as the scatter works on it (20 bytes).
struct Plant {
  float x = 0, y = 0; // local metres
  float radiusM = 0;  // current collision radius (grows in the survival run)
  float heightM = 0;
  std::uint16_t species = 0; // index into the scene's species list
  std::uint8_t age = 0;      // iterations survived
  std::uint8_t rotation = 0; // heading, 256 steps per turn
};

// What keys a plant's own random draws: its position's bits and its sort. Two
// plants never share both (they would overlap), and the key does not depend
// on where the plant is in any list, so a tile draws what the island draws.
inline std::uint64_t placeKey(const Plant& p) {
  std::uint32_t bx, by;
  std::memcpy(&bx, &p.x, 4);
  std::memcpy(&by, &p.y, 4);
  return (std::uint64_t(bx) << 32 | by) ^ (std::uint64_t(p.species) * 0x9E3779B97F4A7C15ull);
}

// A plant's crown radius as drawn, full-grown: within its species' range, from
// its height's place in the height range (a taller plant is wider) and as much
// again from its own position's hash, so no two are alike.
double fullCrownRadiusM(const SpeciesDef& s, const Plant& p);
// As it stands: the full crown x the share of its full size it has grown to.
inline double crownRadiusM(const SpeciesDef& s, const Plant& p) {
  return fullCrownRadiusM(s, p) * (double(p.radiusM) / s.radiusM);
}

// Square regions of region_m aligned to the DEM grid's north-west corner: the
// renderer culls them as a whole; terrain tiles are whole multiples of them.
// A tile of a tiled build scatters over a window of the island's grid: its
// regions are numbered from 0 here, but their corners, random streams and pass
// parity come from their place on the island's grid, so the window gives the
// same plants as the whole island (docs/tiling.md).
struct RegionGrid {
  double xMinM = 0, yMaxM = 0, regionM = 128; // the island's north-west corner
  double widthM = 0, heightM = 0;             // the island's extent
  int cols = 0, rows = 0;                     // this grid's (a window's) regions
  int col0 = 0, row0 = 0;                     // the window's first region on the island
  int islandCols = 0, islandRows = 0;         // the island's regions (0: this grid's)
  static RegionGrid over(const geo::GridSpec& g, double regionM);
  // Regions [col0, col0 + cols) x [row0, row0 + rows) of this (island) grid, clipped to it.
  RegionGrid window(int col0, int row0, int cols, int rows) const;
  int count() const { return cols * rows; }
  int indexOf(double x, double y) const; // this grid's region, clamped to it
  // The same, or -1 where the point lies in an island region outside this window
  // (points off the island are clamped to its edge regions, as by indexOf).
  int windowIndexOf(double x, double y) const;
  double x0(int col) const { return xMinM + (col0 + col) * regionM; }
  double y1(int row) const { return yMaxM - (row0 + row) * regionM; }
  // A region's bounds clipped to the island's extent, the same bits in every window.
  double clippedX0(int col) const { return std::max(xMinM, x0(col)); }
  double clippedX1(int col) const { return std::min(xMinM + widthM, x0(col) + regionM); }
  double clippedY1(int row) const { return std::min(yMaxM, y1(row)); }
  double clippedY0(int row) const { return std::max(yMaxM - heightM, y1(row) - regionM); }
  int islandCol(int region) const { return col0 + region % cols; }
  int islandRow(int region) const { return row0 + region / cols; }
  // The region's index on the island's grid: what keys its random streams.
  std::uint64_t islandIndex(int region) const {
    return std::uint64_t(islandRow(region)) * std::uint64_t(islandCols ? islandCols : cols) +
           std::uint64_t(islandCol(region));
  }
};

// A grass billboard in 4 bytes: its position inside its region in 1/4096
// steps (3 cm in a 128 m region; region_m is at most 1024 m), the index of its
// species among the scene's grass species (at most 16) and its height between
// the species' min and max in 16 steps. Its heading is a hash of the bits
// (rotation()): one value fewer to store for 30 M instances on an island.
struct GrassInstance {
  std::uint32_t bits = 0;
  static constexpr int kSteps = 4096;
  static GrassInstance make(int u, int v, int grassIndex, int scale) {
    return {std::uint32_t(u & 0xFFF) | std::uint32_t(v & 0xFFF) << 12 |
            std::uint32_t(grassIndex & 0xF) << 24 | std::uint32_t(scale & 0xF) << 28};
  }
  int u() const { return int(bits & 0xFFFu); }         // east from the region's west edge
  int v() const { return int((bits >> 12) & 0xFFFu); } // south from its north edge
  int grassIndex() const { return int((bits >> 24) & 0xFu); }
  float scale() const { return float(bits >> 28) / 15.0f; } // 0..1
  // Heading in 256 steps per turn, the same wherever it is read.
  std::uint8_t rotation() const {
    std::uint32_t h = bits * 0x9E3779B1u;
    return std::uint8_t((h ^ (h >> 15)) >> 24);
  }
};
static_assert(sizeof(GrassInstance) == 4);

struct GrassField {
  RegionGrid regions;
  std::vector<int> species;                          // grass index -> scene species index
  std::vector<std::vector<GrassInstance>> perRegion; // region-major
  std::size_t candidates = 0;
  std::size_t total() const;
  // Local position of an instance of region r.
  std::array<double, 2> position(int region, const GrassInstance& g) const;
  int speciesOf(const GrassInstance& g) const {
    return std::size_t(g.grassIndex()) < species.size() ? species[std::size_t(g.grassIndex())] : -1;
  }
};

// A high-cover plant as the renderer reads it, 16 bytes: its position inside
// its region in 1/65536 steps, its ground height on the drawn terrain, species,
// heading, age, and its current height and collision radius in centimetres.
struct PlantInstance {
  std::uint16_t u = 0, v = 0; // east / south of the region's north-west corner
  float z = 0;                // metres, on LOD 0 of the terrain
  std::uint16_t species = 0;  // index into the scene's species list
  std::uint8_t rotation = 0;  // 256 steps per turn
  std::uint8_t age = 0;
  std::uint16_t heightCm = 0, radiusCm = 0;
};
static_assert(sizeof(PlantInstance) == 16);

} // namespace macchia::scatter
