#pragma once
// The cover in the DIR bundle: grass.bin (every grass instance, compact, for the
// renderer) and plants.csv (one row per high-cover plant).
#include "scatter/plants.hpp"

#include <string>
#include <vector>

namespace macchia::scatter {

// grass.bin, little endian:
//   "MACGRASS" u32 version=1, f64 xMin, f64 yMax, f64 region_m, i32 cols, i32 rows,
//   u32 species count, per species: u16 name length + bytes,
//   per region (cols x rows, row-major): u64 offset (instances), u32 count,
//   then every GrassInstance (8 bytes: u16 u, u16 v, u8 species, u8 scale, u8 rotation, u8 0).
void writeGrassFile(const std::string& path, const GrassField& grass,
                    const std::vector<std::string>& speciesNames);
GrassField readGrassFile(const std::string& path, std::vector<std::string>* speciesNames = nullptr);

// plants.csv as written by the build: the instances back, for the renderer and tests.
struct PlantRow {
  std::string species;
  double x = 0, y = 0, z = 0, radiusM = 0, heightM = 0, rotationDeg = 0, scale = 1;
  int age = 0;
};
std::vector<PlantRow> readPlantsCsv(const std::string& path);

} // namespace macchia::scatter
