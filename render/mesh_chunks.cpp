#include "render/mesh_chunks.hpp"

namespace macchia::render {

namespace {
void drawChunk(const MeshChunk& c) {
  glDrawElements(GL_TRIANGLES, GLsizei(c.indexCount), GL_UNSIGNED_INT,
                 reinterpret_cast<void*>(c.firstIndex * sizeof(std::uint32_t)));
}
} // namespace

std::array<std::size_t, 2> drawVisibleChunks(const std::vector<MeshChunk>& chunks,
                                             const glm::dmat4& vp, const glm::dvec3& cam,
                                             double nearM,
                                             const std::function<void(bool)>& detail) {
  std::array<std::size_t, 2> drawn{0, 0};
  const glm::dmat4 m = glm::transpose(vp);
  const glm::dvec4 planes[5] = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] - m[2]};
  for (const MeshChunk& c : chunks) {
    bool visible = true;
    for (const auto& pl : planes)
      if (glm::dot(glm::dvec3(pl), c.centre) + pl.w < -c.radiusM * glm::length(glm::dvec3(pl)))
        visible = false;
    if (!visible) continue;
    const bool near = glm::length(c.centre - cam) - c.radiusM < nearM;
    detail(near);
    drawChunk(c);
    drawn[near ? 0 : 1] += c.items;
  }
  return drawn;
}

std::size_t drawChunksNear(const std::vector<MeshChunk>& chunks, const glm::dvec3& centre,
                           double radiusM) {
  std::size_t drawn = 0;
  for (const MeshChunk& c : chunks) {
    if (glm::length(c.centre - centre) > radiusM + c.radiusM) continue;
    drawChunk(c);
    drawn += c.items;
  }
  return drawn;
}

} // namespace macchia::render
