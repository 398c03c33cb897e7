#pragma once
// Terrain cover as compact instances: local metres, species index, a few bytes
// more. Lat/lon are derived on export.
#include "geo/grid.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::scatter {

enum class SpeciesKind : std::uint8_t { Grass, Shrub, Tree, Rock };

struct SpeciesDef {
  std::string name;
  SpeciesKind kind = SpeciesKind::Shrub;
  double radiusM = 1.0; // collision radius at full size (high cover)
  double heightMinM = 0.5, heightMaxM = 1.0;
  double densityPerHa = 100.0; // high cover: plants per hectare where the weight is 1
  double seedRadiusM = 5.0;    // survival: seeds fall within this distance
  int seedsPerIteration = 2;
  int maturityAge = 2;                  // seeds from this age on
  int maxAge = 40;                      // dies after this many iterations
  double growth = 0.1;                  // share of full size gained per iteration
  std::array<std::uint8_t, 3> colour{}; // scatter plots and legends
  bool highCover() const { return kind != SpeciesKind::Grass; }
};

// A high-cover plant (20 bytes).
struct Plant {
  float x = 0, y = 0; // local metres
  float radiusM = 0;  // current collision radius (grows in the survival run)
  float heightM = 0;
  std::uint16_t species = 0; // index into the scene's species list
  std::uint8_t age = 0;      // iterations survived
  std::uint8_t rotation = 0; // heading, 256 steps per turn
};

// Square regions of region_m aligned to the DEM grid's north-west corner: the
// renderer culls them as a whole; terrain tiles are whole multiples of them.
struct RegionGrid {
  double xMinM = 0, yMaxM = 0, regionM = 128;
  int cols = 0, rows = 0;
  static RegionGrid over(const geo::GridSpec& g, double regionM);
  int count() const { return cols * rows; }
  int indexOf(double x, double y) const;
  double x0(int col) const { return xMinM + col * regionM; }
  double y1(int row) const { return yMaxM - row * regionM; }
};

// A grass billboard in 8 bytes: position inside its region in 1/65536 steps.
struct GrassInstance {
  std::uint16_t u = 0, v = 0; // east / south offset from the region's north-west corner
  std::uint8_t species = 0;
  std::uint8_t scale = 0;    // height between the species' min and max, 0..255
  std::uint8_t rotation = 0; // 256 steps per turn
  std::uint8_t reserved = 0;
};

struct GrassField {
  RegionGrid regions;
  std::vector<std::vector<GrassInstance>> perRegion; // region-major
  std::size_t candidates = 0;
  std::size_t total() const;
  // Local position of an instance of region r.
  std::array<double, 2> position(int region, const GrassInstance& g) const;
};

} // namespace macchia::scatter
