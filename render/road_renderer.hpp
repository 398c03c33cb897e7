#pragma once
// OSM's roads (roads.bin: each its own ribbon mesh) in one static buffer in
// chunks: culled to the view, textured near, plain far.
#include "render/mesh_chunks.hpp"
#include "town/roads.hpp"

#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace macchia::render {

class RoadRenderer {
public:
  explicit RoadRenderer(const std::vector<town::Road>& roads);
  ~RoadRenderer();
  // Returns the roads drawn.
  std::size_t draw(const glm::dvec3& camera, const glm::dmat4& viewProj,
                   const std::function<void(unsigned)>& common);
  static constexpr double kChunkM = 200, kNearM = 500;

private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  std::vector<MeshChunk> chunks_;
};

} // namespace macchia::render
