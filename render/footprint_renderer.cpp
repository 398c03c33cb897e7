#include "render/footprint_renderer.hpp"

#include "geo/colour_space.hpp"
#include "render/gl_util.hpp"
#include "render/shader_sources.hpp"

#include <algorithm>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <map>
#include <string>

namespace macchia::render {

struct FootprintRenderer::Gpu {
  GlObject prog, shadowProg;
  MeshGpu mesh;
};

FootprintRenderer::FootprintRenderer(const std::vector<town::Footprint>& footprints)
    : gpu_(std::make_unique<Gpu>()) {
  const std::string head = std::string("#version 420 core\n") + shaders::kCommon;
  gpu_->prog = makeProgram("footprint", (head + shaders::kFootprintVert).c_str(),
                           (head + shaders::kFootprintFrag).c_str());
  gpu_->shadowProg =
      makeProgram("footprint shadow", (head + shaders::kFootprint_shadowVert).c_str(),
                  (head + shaders::kBuilding_shadowFrag).c_str());
  // Chunks by the footprint's centre, in row order (the same buffer on any run).
  std::map<std::pair<int, int>, std::vector<const town::Footprint*>> byChunk;
  for (const town::Footprint& f : footprints) {
    if (!f.drawn || f.indices.empty()) continue;
    const auto b = f.bounds();
    byChunk[{int(std::floor(0.5 * (b[1] + b[3]) / kChunkM)),
             int(std::floor(0.5 * (b[0] + b[2]) / kChunkM))}]
        .push_back(&f);
  }
  std::vector<float> v;
  std::vector<std::uint32_t> idx;
  auto linear = [](const std::array<std::uint8_t, 3>& c) {
    return glm::vec3(geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2]));
  };
  for (const auto& [key, list] : byChunk) {
    Chunk c;
    c.firstIndex = idx.size();
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const town::Footprint* f : list) {
      const auto base = std::uint32_t(v.size() / 14);
      const glm::vec3 wall = linear(f->wall), roof = linear(f->roofColour);
      const float storeyM = 0.1f * float(f->storeyDm);
      for (const town::FootprintVertex& p : f->vertices) {
        const glm::vec3 col = p.kind == town::FaceKind::Wall ? wall : roof;
        v.insert(v.end(), {p.x, p.y, p.z, p.nx, p.ny, p.nz, col.r, col.g, col.b, float(p.kind),
                           p.along, f->eavesM - p.z, p.z - f->bottomM, storeyM});
        lo = glm::min(lo, glm::dvec3(p.x, p.y, p.z));
        hi = glm::max(hi, glm::dvec3(p.x, p.y, p.z));
      }
      for (std::uint32_t k : f->indices)
        idx.push_back(base + k);
    }
    c.indexCount = idx.size() - c.firstIndex;
    c.buildings = list.size();
    c.centre = 0.5 * (lo + hi);
    c.radiusM = 0.5 * glm::length(hi - lo) + 1;
    chunks_.push_back(c);
  }
  if (!idx.empty()) gpu_->mesh = uploadMesh(v, idx, {3, 3, 4, 4});
}

FootprintRenderer::~FootprintRenderer() = default;

FootprintStats FootprintRenderer::draw(const glm::dvec3& cam, const glm::dmat4& vp,
                                       const std::function<void(unsigned)>& common,
                                       unsigned colourMap) {
  FootprintStats st;
  if (chunks_.empty()) return st;
  const glm::dmat4 m = glm::transpose(vp);
  const glm::dvec4 planes[5] = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] - m[2]};
  const GLuint p = gpu_->prog.id();
  common(p);
  glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(glm::mat4(vp)));
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, colourMap);
  glUniform1i(uniform(p, "uColourMap"), 2);
  glEnable(GL_CULL_FACE);
  glBindVertexArray(gpu_->mesh.vao.id());
  for (const Chunk& c : chunks_) {
    bool visible = true;
    for (const auto& pl : planes)
      if (glm::dot(glm::dvec3(pl), c.centre) + pl.w < -c.radiusM * glm::length(glm::dvec3(pl)))
        visible = false;
    if (!visible) continue;
    const bool near = glm::length(c.centre - cam) - c.radiusM < kNearM;
    glUniform1f(uniform(p, "uDetail"), near ? 1.0f : 0.0f);
    glDrawElements(GL_TRIANGLES, GLsizei(c.indexCount), GL_UNSIGNED_INT,
                   reinterpret_cast<void*>(c.firstIndex * sizeof(std::uint32_t)));
    (near ? st.near : st.far) += c.buildings;
  }
  glBindVertexArray(0);
  return st;
}

std::size_t FootprintRenderer::drawShadows(const std::array<ShadowCascade, 2>& cascades,
                                           unsigned fbo, unsigned depthArray, int mapSize,
                                           const std::function<void(unsigned)>& common) {
  if (chunks_.empty()) return 0;
  std::size_t drawn = 0;
  beginShadowCasters(fbo, mapSize);
  const GLuint p = gpu_->shadowProg.id();
  glUseProgram(p);
  common(p);
  glBindVertexArray(gpu_->mesh.vao.id());
  for (std::size_t ci = 0; ci < cascades.size(); ++ci) {
    const ShadowCascade& sc = cascades[ci];
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depthArray, 0, GLint(ci));
    glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE,
                       glm::value_ptr(glm::mat4(sc.viewProj)));
    for (const Chunk& c : chunks_) {
      if (glm::length(c.centre - sc.centre) > sc.radiusM + c.radiusM) continue;
      glDrawElements(GL_TRIANGLES, GLsizei(c.indexCount), GL_UNSIGNED_INT,
                     reinterpret_cast<void*>(c.firstIndex * sizeof(std::uint32_t)));
      drawn += c.buildings;
    }
  }
  endShadowCasters();
  glBindVertexArray(0);
  return drawn;
}

} // namespace macchia::render
