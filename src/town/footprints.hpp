#pragma once
// Buildings with footprints of their own (OpenStreetMap's polygons, holes and
// building:parts): the polygon, its heights, roof and colours, and the mesh
// the pipeline made of it (walls, roof), so that the renderer, scene.glb and
// the 3D Tiles draw the same triangles without meshing anything.
// footprints.bin holds them; buildings.geojson has them for people.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace macchia::town {

// roof:shape as drawn: flat, hipped (also pyramidal, half-hipped: CGAL's
// straight skeleton gives every polygon one) and gabled (a ridge along the
// footprint's long axis, gable walls at its ends).
enum class RoofShape : std::uint8_t { Flat, Hipped, Gabled };
const char* roofShapeName(RoofShape r);

// A wall, a pitched roof, a flat top, a pool's water.
enum class FaceKind : std::uint8_t { Wall, Roof, Terrace, Water };

// 32 bytes, little endian in footprints.bin.
struct FootprintVertex {
  float x = 0, y = 0, z = 0;    // local metres
  float nx = 0, ny = 0, nz = 0; // unit normal
  float along = 0;              // walls: metres along the ring (windows are spaced along it)
  FaceKind kind = FaceKind::Wall;
  std::uint8_t pad[3]{};
};
static_assert(sizeof(FootprintVertex) == 32);

using Ring2 = std::vector<std::array<float, 2>>;

struct Footprint {
  std::int64_t osmId = 0;
  bool relation = false;    // a multipolygon relation's id, else a way's
  bool part = false;        // building:part
  bool drawn = true;        // false for an outline whose building:parts are drawn instead
  bool pool = false;        // a pool or pond too small for a lake: a basin, its top water
  std::vector<Ring2> rings; // the outer ring counter-clockwise, then the holes clockwise
  float baseM = 0;          // the lowest drawn ground under it (metres, absolute)
  float bottomM = 0; // the walls' foot: the base, or over it by min_height (a part on columns)
  float eavesM = 0;  // the walls' top
  float topM = 0;    // the roof's top (the eaves for a flat roof)
  RoofShape roof = RoofShape::Flat;
  std::uint8_t storeys = 1;   // as tagged (building:levels) or drawn from [town]
  std::uint8_t storeyDm = 31; // a storey's height, decimetres (windows)
  std::array<std::uint8_t, 3> wall{236, 232, 222}, roofColour{168, 84, 56}; // sRGB
  // Which of the heights, the roof and the colours came from tags.
  bool heightTagged = false, levelsTagged = false, roofTagged = false, colourTagged = false;
  std::vector<FootprintVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise from outside
  double areaM2() const;               // the footprint's, holes taken out
  std::array<float, 4> bounds() const; // x0, y0, x1, y1 of the outer ring
};

// Signed area of a ring (positive counter-clockwise), square metres.
double ringAreaM2(const Ring2& r);
// Whether (x, y) lies inside the footprint (even-odd over its rings), or within
// `marginM` of its outline.
bool footprintNear(const Footprint& f, double x, double y, double marginM);

// footprints.bin: magic "MACFOOTP", u32 version (1), u64 count, then each
// footprint: its fixed fields, ring sizes and points, vertices, indices.
void writeFootprintsFile(const std::string& path, const std::vector<Footprint>& footprints);
// Throws InputError naming the file and what is wrong with it.
std::vector<Footprint> readFootprintsFile(const std::string& path);

} // namespace macchia::town
