#pragma once
// Footprint buildings (footprints.bin: OSM's, each its own mesh) in one
// static vertex buffer, grouped into square chunks: a chunk is culled to the
// view and drawn with detail (windows, roof tiles) when near, plain when far.
#include "render/mesh_chunks.hpp"
#include "render/shadow_cascades.hpp"
#include "town/footprints.hpp"

#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace macchia::render {

struct FootprintStats {
  std::size_t near = 0, far = 0; // buildings drawn with and without detail
};

class FootprintRenderer {
public:
  explicit FootprintRenderer(const std::vector<town::Footprint>& footprints);
  ~FootprintRenderer();
  FootprintStats draw(const glm::dvec3& camera, const glm::dmat4& viewProj,
                      const std::function<void(unsigned)>& common, unsigned colourMap);
  // Chunks near each cascade's sphere into its layer; returns the buildings drawn.
  std::size_t drawShadows(const std::array<ShadowCascade, 2>& cascades, unsigned fbo,
                          unsigned depthArray, int mapSize,
                          const std::function<void(unsigned)>& common);
  static constexpr double kChunkM = 200;
  static constexpr double kNearM = 700; // as the generated town's (building_renderer.hpp)

private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  std::vector<MeshChunk> chunks_;
};

} // namespace macchia::render
