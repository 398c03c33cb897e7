#pragma once
// A static mesh of many small things (OSM's buildings, its roads) in one
// vertex buffer, grouped into square chunks by where each thing's centre is:
// a chunk is culled to the view, and drawn with detail when near.
#include "render/gl_util.hpp"

#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <vector>

namespace macchia::render {

struct MeshChunk {
  glm::dvec3 centre{0.0};
  double radiusM = 0;
  std::size_t firstIndex = 0, indexCount = 0, items = 0;
};

// Items by chunk of `chunkM`, in row order (the same buffer on any run);
// `append` adds an item's interleaved vertices (`stride` floats, the first
// three its position) and its indices, counted from the vertex it starts at.
template <class Item>
std::vector<MeshChunk>
chunkItems(const std::vector<const Item*>& items, double chunkM, std::size_t stride,
           const std::function<std::array<double, 2>(const Item&)>& centre,
           const std::function<void(const Item&, std::vector<float>&, std::vector<std::uint32_t>&,
                                    std::uint32_t)>& append,
           std::vector<float>& v, std::vector<std::uint32_t>& idx) {
  std::map<std::pair<int, int>, std::vector<const Item*>> byChunk;
  for (const Item* it : items) {
    const auto c = centre(*it);
    byChunk[{int(std::floor(c[1] / chunkM)), int(std::floor(c[0] / chunkM))}].push_back(it);
  }
  std::vector<MeshChunk> out;
  for (const auto& [key, list] : byChunk) {
    MeshChunk c;
    c.firstIndex = idx.size();
    const std::size_t firstVertex = v.size() / stride;
    for (const Item* it : list)
      append(*it, v, idx, std::uint32_t(v.size() / stride));
    glm::dvec3 lo(1e30), hi(-1e30);
    for (std::size_t k = firstVertex; k < v.size() / stride; ++k) {
      const glm::dvec3 p(v[k * stride], v[k * stride + 1], v[k * stride + 2]);
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    c.indexCount = idx.size() - c.firstIndex;
    c.items = list.size();
    c.centre = 0.5 * (lo + hi);
    c.radiusM = 0.5 * glm::length(hi - lo) + 1;
    out.push_back(c);
  }
  return out;
}

// Draws the chunks the view holds (the mesh's vertex array bound by the
// caller); `detail(near)` is called before each. Returns the items drawn near
// and far.
std::array<std::size_t, 2> drawVisibleChunks(const std::vector<MeshChunk>& chunks,
                                             const glm::dmat4& viewProj, const glm::dvec3& camera,
                                             double nearM, const std::function<void(bool)>& detail);
// Draws the chunks within `radiusM` of `centre`; returns the items drawn.
std::size_t drawChunksNear(const std::vector<MeshChunk>& chunks, const glm::dvec3& centre,
                           double radiusM);

} // namespace macchia::render
