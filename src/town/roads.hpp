#pragma once
// Streets and paths (OpenStreetMap's highway lines) as the pipeline lays them
// and the renderer draws them: each a centre line clipped to the frame, its
// width and surface, and its own mesh (a ribbon levelled across its width,
// draped along it, with kerbs down to the ground; a bridge a deck between its
// ends' heights). roads.bin holds them; roads.geojson has them for people.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::town {

enum class Surface : std::uint8_t { Asphalt, PavingStones, Gravel, Dirt };
const char* surfaceName(Surface s);
// sRGB, the colour a far view and the glTF exports give each surface.
std::array<std::uint8_t, 3> surfaceColour(Surface s);

// 32 bytes, little endian in roads.bin.
struct RoadVertex {
  float x = 0, y = 0, z = 0;    // local metres
  float nx = 0, ny = 0, nz = 0; // unit normal
  float along = 0;              // metres along the centre line
  float across = 0;             // metres from it (left positive; kerbs at +-half width)
};
static_assert(sizeof(RoadVertex) == 32);

struct Road {
  std::int64_t osmId = 0;
  std::string highway; // the class as tagged ("residential", "footway", ...)
  Surface surface = Surface::Asphalt;
  bool bridge = false;
  float widthM = 5;
  std::vector<std::array<float, 2>> line; // the centre line in the frame
  std::vector<RoadVertex> vertices;
  std::vector<std::uint32_t> indices; // triangles, counter-clockwise from outside
  double lengthM() const;
};

// Distance from (x, y) to a road's centre line, metres.
double distanceToLine(const Road& r, double x, double y);

// roads.bin: magic "MACROADS", u32 version (1), u64 count, then each road:
// its fixed fields, its class name, centre line, vertices and indices.
void writeRoadsFile(const std::string& path, const std::vector<Road>& roads);
// Throws InputError naming the file and what is wrong with it.
std::vector<Road> readRoadsFile(const std::string& path);

} // namespace macchia::town
