#pragma once
// Stage 6: the terrain mesh (PIPELINE.md §7).
#include "classify/coast.hpp"
#include "mesh/terrain_mesh.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

namespace macchia {

struct Meshing {
  mesh::TerrainMesh mesh;
  double seconds = 0;
};

Meshing meshTerrain(const MeshOptions& options, const Georeferenced& geo,
                    const classify::Coast& coast);

} // namespace macchia
