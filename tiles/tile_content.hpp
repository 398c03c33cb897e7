#pragma once
// The contents of a 3D Tiles tileset, each a GLB placed on the globe vertex
// by vertex (geo::GlobePlacement): a node's matrix carries the ECEF centre
// and the east-north-up axes there (glTF's y up), its vertices the exact
// offsets from it, so that float precision holds and the Earth curves.
#include "bundle/bundle.hpp"
#include "export/glb_parts.hpp"
#include "geo/globe.hpp"
#include "tiles/terrain_tree.hpp"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace macchia::tiles {

// A 3D Tiles bounding box: centre and three half-axes, ECEF metres.
struct Box {
  geo::Ecef centre{};
  std::array<geo::Ecef, 3> halfAxes{};
  std::array<double, 12> json() const;
};

// ECEF points in the east-north-up frame at a centre; their box.
class EnuFrame {
public:
  EnuFrame(const geo::GlobePlacement& globe, double xM, double yM, double zM);
  // An ECEF point as glTF coordinates of the frame (east, up, south).
  std::array<float, 3> gltf(const geo::Ecef& p) const;
  // An ECEF direction, likewise.
  std::array<float, 3> gltfDir(const geo::Ecef& d) const;
  // The glTF node matrix (column-major) that puts the frame on the globe.
  std::array<double, 16> matrix() const;
  // Grows the box by an ECEF point.
  void include(const geo::Ecef& p);
  Box box() const;

private:
  geo::Ecef c_{};
  geo::GlobePlacement::Enu axes_;
  std::array<double, 3> lo_{1e300, 1e300, 1e300}, hi_{-1e300, -1e300, -1e300};
};

// The water over a node, so that any 3D Tiles client draws the sea and the
// lakes with the terrain (a plain glTF material each): quads at each water's
// level over its cells, in blocks of `blockCells` a side for coarse nodes, and
// a block round them so that the water meets the terrain rising from its bed.
// Triangles, local metres (x, y, z).
struct NodeWater {
  std::vector<std::array<float, 3>> sea, lakes;
};
NodeWater nodeWater(const bundle::SceneBundle& scene, double x0, double y0, double x1, double y1,
                    int blockCells);

// The water over a terrain vertex: its cell's (the sea's or a lake's level);
// its bed sinks from a cell off the shore to three (the sea's shore distance; a
// lake's cells with a lake cell all round). Holds a reference to `scene`.
WaterLevel waterLevelOf(const bundle::SceneBundle& scene);

// The terrain of one node: its mesh, the colour map's window over it (at
// most maxTexturePx a side) as its texture, and its water (materials "sea"
// and "lake"). Returns its box.
Box writeTerrainContent(const std::string& path, const NodeMesh& mesh, const io::Image8& colourMap,
                        const geo::GlobePlacement& globe, int maxTexturePx,
                        const NodeWater& water = {});

// The plant models and the town's unit meshes, once for the tileset: a
// buffer file and PNGs that every cover content refers to (models/).
struct ModelLibrary {
  using json = exporting::json;
  json views = json::array(), accessors = json::array(), meshes = json::array(),
       materials = json::array(), images = json::array(), textures = json::array(),
       samplers = json::array();
  std::size_t bufferBytes = 0;
  std::string bufferUri; // relative to a content file
  // mesh index per species (kVariants each, -1 where it has no model) and
  // for the town: a box per wall colour, then the tiled roof.
  std::vector<std::array<int, 4>> plantMesh;
  std::vector<float> modelHeightM, modelCrownM;
  std::vector<int> wallMesh;
  int roofMesh = -1;
};
// Writes DIR/models/ (through `pathFor`, relative names) and returns its index.
ModelLibrary writeModelLibrary(const bundle::SceneBundle& scene,
                               const std::function<std::string(const std::string&)>& pathFor,
                               int lod);

struct CoverBlock {
  std::vector<scatter::PlacedPlant> plants;
  std::vector<std::array<float, 3>> grass; // x, y, z local
  std::vector<std::array<std::uint8_t, 3>> grassColour;
  std::vector<const town::Building*> buildings;
  std::vector<const town::Footprint*> footprints; // OSM's, drawn ones only
  std::vector<const town::Road*> roads;           // OSM's, by their middle point
};
struct CoverCounts {
  std::size_t plants = 0, grass = 0, buildings = 0, roads = 0;
};
// One block of cover: instanced plants and buildings, grass as points.
Box writeCoverContent(const std::string& path, const CoverBlock& block, const ModelLibrary& lib,
                      const bundle::SceneBundle& scene, const geo::GlobePlacement& globe,
                      double centreX, double centreY, CoverCounts& counts);

} // namespace macchia::tiles
