#pragma once
// Buildings as the pipeline lays them out and the renderer draws them: an
// oriented box on the ground (footprint, walls to the eaves) and its roof.
// buildings.bin holds them for the renderer; buildings.geojson for people.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::town {

enum class Roof : std::uint8_t { Flat, Tiled }; // a flat terrace, or a terracotta hip roof

// Whitewash, limestone, cream, pale ochre, ochre, pale grey (sRGB).
inline constexpr std::array<std::array<std::uint8_t, 3>, 6> kWallColours{{{236, 232, 222},
                                                                          {214, 202, 178},
                                                                          {230, 216, 184},
                                                                          {222, 196, 150},
                                                                          {206, 170, 116},
                                                                          {196, 194, 188}}};
inline constexpr std::array<std::uint8_t, 3> kTerracotta{168, 84, 56};
inline constexpr std::array<std::uint8_t, 3> kTerrace{200, 196, 188}; // a flat roof's concrete

// 32 bytes, little endian in buildings.bin.
struct Building {
  float x = 0, y = 0;           // footprint centre, local metres
  float widthM = 0, depthM = 0; // along its heading and across it
  float headingRad = 0;         // the width axis, counter-clockwise from east
  float baseM = 0;              // the walls' foot: the lowest ground under the footprint
  float eavesM = 0;             // the walls' top, metres (absolute)
  std::uint8_t storeys = 1;
  Roof roof = Roof::Flat;
  std::uint8_t wall = 0;      // index into kWallColours
  std::uint8_t storeyDm = 31; // a storey's height, decimetres (20..60)
  // The footprint's corners, counter-clockwise from the back left.
  std::array<std::array<double, 2>, 4> corners() const;
  // Whether (x, y) lies within `marginM` of the footprint (inside it when 0).
  bool near(double px, double py, double marginM) const;
  double areaM2() const { return double(widthM) * depthM; }
  // The height of a tiled roof's ridge over the eaves.
  double ridgeM() const;
};
static_assert(sizeof(Building) == 32);

// buildings.bin: magic "MACBUILD", u32 version (1), u32 record bytes (32),
// u64 count, then the records.
void writeBuildingsFile(const std::string& path, const std::vector<Building>& buildings);
// Throws InputError naming the file and what is wrong with it.
std::vector<Building> readBuildingsFile(const std::string& path);

} // namespace macchia::town
