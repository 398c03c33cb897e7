#pragma once
#include "geo/local_frame.hpp"
#include "mesh/terrain_mesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace macchia::mesh {

struct GltfOptions {
  std::vector<std::uint8_t> baseColourPng; // optional texture over TEXCOORD_0 (the colour map)
  std::string name = "terrain";
};

// terrain.glb: glTF 2.0 binary, metres, +Y up (x east, y up, z south), one
// node per tile at LOD 0 in the scene; coarser LODs are further nodes linked
// from LOD 0 through MSFT_lod (listed in extensionsUsed, not required), so a
// viewer without it shows LOD 0 only. The frame's origin is in asset.extras.
void writeTerrainGlb(const std::string& path, const TerrainMesh& mesh, const geo::LocalFrame* frame,
                     const GltfOptions& options = {});

} // namespace macchia::mesh
