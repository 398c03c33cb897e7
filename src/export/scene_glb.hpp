#pragma once
// DIR/scene.glb: the whole scene in one glTF — terrain tiles (LOD 0), every
// high-cover plant as an instance of its species' model (EXT_mesh_gpu_instancing,
// used but not required), a documented subset of the grass, and the town's
// buildings (boxes per wall colour and tiled roofs, instanced), all standing on
// `ground` (the drawn surface, as the renderer places them); meshopt-compressed.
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
  std::size_t footprintBuildings = 0; // OSM's, one mesh
  std::size_t roads = 0;              // OSM's streets, one mesh
};

// Grass: every k-th instance, k the smallest that keeps at most `maxGrass`
// (viewers choke on millions of instances); each species a crossed-quad
// billboard textured with its blade texture (alpha mask). `meshopt`: geometry
// and instance attributes compressed (EXT_meshopt_compression, required).
SceneGlbStats writeSceneGlb(const std::string& path, const Scene& scene, const Georeferenced& geo,
                            const Meshing& mesh, const Scattering& cover,
                            const std::optional<Texturing>& texturing,
                            const geo::TerrainSurface& ground,
                            const std::vector<town::Building>& buildings,
                            const std::vector<town::Footprint>& footprints,
                            const std::vector<town::Road>& roads, std::size_t maxGrass = 100000,
                            bool meshopt = true);

} // namespace macchia::exporting
