#pragma once
// DIR/scene.glb: the whole scene in one glTF — terrain tiles (LOD 0), every
// high-cover plant as an instance of its species' model (EXT_mesh_gpu_instancing,
// used but not required) or a bounded subset as plain nodes, a documented subset
// of the grass, and the town's buildings (boxes per wall colour and tiled roofs),
// all standing on `ground` (the drawn surface, as the renderer places them).
#include "scene/scene.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "stages/scattering.hpp"
#include "stages/texturing.hpp"
#include "town/buildings.hpp"
#include "town/footprints.hpp"
#include "town/roads.hpp"

#include <optional>
#include <string>

namespace macchia::exporting {

struct SceneGlbStats {
  std::size_t plantInstances = 0, grassInstances = 0, grassTotal = 0, buildingInstances = 0;
  std::size_t plantsTotal = 0, plantSubsetEvery = 1; // plain nodes: every k-th plant
  std::size_t footprintBuildings = 0;                // OSM's, one mesh
  std::size_t roads = 0;                             // OSM's streets, one mesh
};

struct SceneGlbOptions {
  // Grass: every k-th instance, k the smallest that keeps at most `maxGrass`
  // (viewers choke on millions of instances); each species a crossed-quad
  // billboard textured with its blade texture (alpha mask).
  std::size_t maxGrass = 100000;
  // Geometry and instance attributes compressed (EXT_meshopt_compression, required).
  bool meshopt = false;
  // For importers without EXT_mesh_gpu_instancing: every k-th plant as a plain
  // node sharing its variant's mesh, k the smallest that keeps at most
  // `plainNodes` (plants and grass tufts together, grass a fifth of them), and
  // the town's boxes baked into plain meshes; no extension used.
  bool plain = false;
  std::size_t plainNodes = 20000;
};

SceneGlbStats writeSceneGlb(const std::string& path, const Scene& scene, const Georeferenced& geo,
                            const Meshing& mesh, const Scattering& cover,
                            const std::optional<Texturing>& texturing,
                            const geo::TerrainSurface& ground,
                            const std::vector<town::Building>& buildings,
                            const std::vector<town::Footprint>& footprints,
                            const std::vector<town::Road>& roads, const SceneGlbOptions& options);

} // namespace macchia::exporting
