#pragma once
#include "mesh/terrain_mesh.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace macchia::mesh {

// Where the local frame sits on Earth, for asset.extras.
struct GltfFrame {
  double originLat = 0, originLon = 0;
  std::string crs;
};

struct GltfOptions {
  std::vector<std::uint8_t> baseColourPng; // optional texture over TEXCOORD_0 (the colour map)
  std::string name = "terrain";
  std::optional<GltfFrame> frame; // none for a plain heightmap (`macchia mesh`)
};

// terrain.glb: glTF 2.0 binary, metres, +Y up (x east, y up, z south), one
// node per tile at LOD 0 in the scene; coarser LODs are further nodes linked
// from LOD 0 through MSFT_lod (listed in extensionsUsed, not required), so a
// viewer without it shows LOD 0 only. The frame's origin is in asset.extras.
void writeTerrainGlb(const std::string& path, const TerrainMesh& mesh,
                     const GltfOptions& options = {});

} // namespace macchia::mesh
