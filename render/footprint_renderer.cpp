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
  std::vector<const town::Footprint*> drawn;
  for (const town::Footprint& f : footprints)
    if (f.drawn && !f.indices.empty()) drawn.push_back(&f);
  auto linear = [](const std::array<std::uint8_t, 3>& c) {
    return glm::vec3(geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2]));
  };
  std::vector<float> v;
  std::vector<std::uint32_t> idx;
  chunks_ = chunkItems<town::Footprint>(
      drawn, kChunkM, 14,
      [](const town::Footprint& f) {
        const auto b = f.bounds();
        return std::array<double, 2>{0.5 * (b[0] + b[2]), 0.5 * (b[1] + b[3])};
      },
      [&](const town::Footprint& f, std::vector<float>& out, std::vector<std::uint32_t>& ids,
          std::uint32_t base) {
        const glm::vec3 wall = linear(f.wall), roof = linear(f.roofColour);
        const float storeyM = 0.1f * float(f.storeyDm);
        for (const town::FootprintVertex& p : f.vertices) {
          const glm::vec3 col = p.kind == town::FaceKind::Wall ? wall : roof;
          out.insert(out.end(), {p.x, p.y, p.z, p.nx, p.ny, p.nz, col.r, col.g, col.b,
                                 float(p.kind), p.along, f.eavesM - p.z, p.z - f.bottomM, storeyM});
        }
        for (std::uint32_t k : f.indices)
          ids.push_back(base + k);
      },
      v, idx);
  if (!idx.empty()) gpu_->mesh = uploadMesh(v, idx, {3, 3, 4, 4});
}

FootprintRenderer::~FootprintRenderer() = default;

FootprintStats FootprintRenderer::draw(const glm::dvec3& cam, const glm::dmat4& vp,
                                       const std::function<void(unsigned)>& common,
                                       unsigned colourMap) {
  FootprintStats st;
  if (chunks_.empty()) return st;
  const GLuint p = gpu_->prog.id();
  common(p);
  glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(glm::mat4(vp)));
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, colourMap);
  glUniform1i(uniform(p, "uColourMap"), 2);
  glEnable(GL_CULL_FACE);
  glBindVertexArray(gpu_->mesh.vao.id());
  const auto drawn = drawVisibleChunks(chunks_, vp, cam, kNearM, [&](bool near) {
    glUniform1f(uniform(p, "uDetail"), near ? 1.0f : 0.0f);
  });
  st.near = drawn[0], st.far = drawn[1];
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
    drawn += drawChunksNear(chunks_, sc.centre, sc.radiusM);
  }
  endShadowCasters();
  glBindVertexArray(0);
  return drawn;
}

} // namespace macchia::render
