#pragma once
// The pieces every glTF export of ours is made of (scene.glb, the 3D Tiles
// contents): a document under construction, the accessors, instancing
// (EXT_mesh_gpu_instancing), plant models with their bark and leaf materials,
// and the town's unit meshes. glTF axes throughout: x east, y up, z south.
#include "mesh/glb_builder.hpp"
#include "models/plant_models.hpp"
#include "town/building_meshes.hpp"
#include "town/footprints.hpp"
#include "town/roads.hpp"

#include <array>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace macchia::io {
struct Image8;
}

namespace macchia::exporting {

using json = nlohmann::ordered_json;

// Local (x east, y north, z up) to glTF (x east, y up, z south).
inline std::array<float, 3> gl(float x, float y, float z) {
  return {x, z, -y};
}

// A glTF being written: its arrays, and images embedded in its binary chunk.
struct GltfDoc {
  mesh::GlbBuilder b;
  json meshes = json::array(), nodes = json::array(), materials = json::array(),
       images = json::array(), textures = json::array(), samplers = json::array();
  // Sampler 0 clamps (colour maps, cut-outs), sampler 1 repeats (bark).
  GltfDoc();
  // Where set, images are files shared by several documents: it stores the
  // PNG and returns its URI (relative to the document); else they are embedded.
  std::function<std::string(const io::Image8&)> imageUri;
  // A PNG of `img` as a texture; returns the texture index.
  int addImage(const io::Image8& img, const std::string& name, int sampler = 0);
  // Sets the arrays on `root` (the empty ones left out) and writes the GLB.
  void write(const std::string& path, json& root);
};

int positionsAccessor(mesh::GlbBuilder& b, const std::vector<std::array<float, 3>>& p);
int normalsAccessor(mesh::GlbBuilder& b, const std::vector<std::array<float, 3>>& n);
int indicesAccessor(mesh::GlbBuilder& b, const std::vector<std::uint32_t>& idx);
int vec2Accessor(mesh::GlbBuilder& b, const std::vector<float>& uv);

// Instance transforms: translation (glTF axes), rotation about +Y, scale
// (across: `across`, or `scale` where it is empty; up: `scale`; along z:
// `depth`, else as across). Each array is encoded and freed before the next
// is made: on an island a species has millions of instances.
json instancing(mesh::GlbBuilder& b, std::vector<std::array<float, 3>>&& t,
                std::vector<float>&& angle, std::vector<float>&& scale,
                std::vector<float>&& across = {}, std::vector<float>&& depth = {});

// The same transforms for importers without EXT_mesh_gpu_instancing: one plain
// node per instance, each naming `mesh` (glTF's own mesh reuse); returns their
// indices, for a parent's "children".
json plainInstanceNodes(GltfDoc& d, int mesh, const std::string& name,
                        const std::vector<std::array<float, 3>>& t, const std::vector<float>& angle,
                        const std::vector<float>& scale, const std::vector<float>& across = {},
                        const std::vector<float>& depth = {});

// The same transforms applied to a mesh's vertices (pos, nrm, idx in glTF axes),
// all instances in one plain mesh: for small meshes with many instances (the
// town's boxes), where a node each would be thousands of importer objects.
void bakeInstances(const std::vector<std::array<float, 3>>& pos,
                   const std::vector<std::array<float, 3>>& nrm,
                   const std::vector<std::uint32_t>& idx,
                   const std::vector<std::array<float, 3>>& t, const std::vector<float>& angle,
                   const std::vector<float>& scale, const std::vector<float>& across,
                   const std::vector<float>& depth, std::vector<std::array<float, 3>>& outPos,
                   std::vector<std::array<float, 3>>& outNrm, std::vector<std::uint32_t>& outIdx);

// A unit building mesh in glTF axes.
void inGltfAxes(const town::UnitMesh& m, std::vector<std::array<float, 3>>& pos,
                std::vector<std::array<float, 3>>& nrm, std::vector<std::uint32_t>& idx);

// A species' materials: plain (rocks: vertex colours alone), or bark and
// leaves (cut out). -1 for those it has not.
struct PlantMaterials {
  int plain = -1, bark = -1, leaves = -1;
};
PlantMaterials addPlantMaterials(GltfDoc& d, const std::string& name, models::Archetype archetype,
                                 std::uint64_t seed);
// One model LOD as a mesh (a primitive per material); returns the mesh index.
int addPlantMesh(GltfDoc& d, const std::string& name, const models::PlantMesh& lod,
                 const PlantMaterials& mats);
// A material of one linear colour.
int addColourMaterial(GltfDoc& d, const std::string& name, const std::array<std::uint8_t, 3>& srgb,
                      double roughness);
// A mesh of one primitive (positions, normals; no texture).
int addPlainMesh(GltfDoc& d, const std::string& name, const std::vector<std::array<float, 3>>& pos,
                 const std::vector<std::array<float, 3>>& nrm,
                 const std::vector<std::uint32_t>& idx, int material);

// Footprint buildings (OSM's) as one mesh of one primitive: their own
// triangles, walls and roofs in their colours (COLOR_0, linear) under a white
// material. `place` maps a local point (metres) and `turn` a local direction
// to the document's axes; by default gl(). -1 when none is drawn.
using PlaceFn = std::function<std::array<float, 3>(double, double, double)>;
int addFootprintMesh(GltfDoc& d, const std::string& name,
                     const std::vector<const town::Footprint*>& footprints,
                     const PlaceFn& place = {}, const PlaceFn& turn = {});

// Roads likewise: one primitive, each surface its colour (COLOR_0). -1 when none.
int addRoadMesh(GltfDoc& d, const std::string& name, const std::vector<const town::Road*>& roads,
                const PlaceFn& place = {}, const PlaceFn& turn = {});
// A mesh of one primitive with per-vertex colours (linear) under a white material.
int addColouredMesh(GltfDoc& d, const std::string& name,
                    const std::vector<std::array<float, 3>>& pos,
                    const std::vector<std::array<float, 3>>& nrm,
                    const std::vector<std::array<float, 3>>& col,
                    const std::vector<std::uint32_t>& idx);

} // namespace macchia::exporting
