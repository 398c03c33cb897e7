#include "render/road_renderer.hpp"

#include "geo/colour_space.hpp"
#include "render/gl_util.hpp"
#include "render/shader_sources.hpp"

#include <glm/gtc/type_ptr.hpp>
#include <string>

namespace macchia::render {

struct RoadRenderer::Gpu {
  GlObject prog;
  MeshGpu mesh;
};

RoadRenderer::RoadRenderer(const std::vector<town::Road>& roads)
    : gpu_(std::make_unique<Gpu>()) {
  const std::string head = std::string("#version 420 core\n") + shaders::kCommon;
  gpu_->prog =
      makeProgram("road", (head + shaders::kRoadVert).c_str(), (head + shaders::kRoadFrag).c_str());
  std::vector<const town::Road*> drawn;
  for (const town::Road& r : roads)
    if (!r.indices.empty()) drawn.push_back(&r);
  std::vector<float> v;
  std::vector<std::uint32_t> idx;
  chunks_ = chunkItems<town::Road>(
      drawn, kChunkM, 10,
      [](const town::Road& r) {
        const auto& m = r.line[r.line.size() / 2];
        return std::array<double, 2>{m[0], m[1]};
      },
      [](const town::Road& r, std::vector<float>& out, std::vector<std::uint32_t>& ids,
         std::uint32_t base) {
        for (const town::RoadVertex& p : r.vertices)
          out.insert(out.end(), {p.x, p.y, p.z, p.nx, p.ny, p.nz, p.along, p.across,
                                 0.5f * r.widthM, float(r.surface)});
        for (std::uint32_t k : r.indices)
          ids.push_back(base + k);
      },
      v, idx);
  if (!idx.empty()) gpu_->mesh = uploadMesh(v, idx, {3, 3, 4});
}

RoadRenderer::~RoadRenderer() = default;

std::size_t RoadRenderer::draw(const glm::dvec3& cam, const glm::dmat4& vp,
                               const std::function<void(unsigned)>& common) {
  if (chunks_.empty()) return 0;
  const GLuint p = gpu_->prog.id();
  common(p);
  glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(glm::mat4(vp)));
  float surfaces[12];
  for (int s = 0; s < 4; ++s) {
    const auto c = town::surfaceColour(town::Surface(s));
    for (int k = 0; k < 3; ++k)
      surfaces[3 * s + k] = geo::srgb8ToLinear(c[std::size_t(k)]);
  }
  glUniform3fv(uniform(p, "uSurface"), 4, surfaces);
  glEnable(GL_CULL_FACE);
  glBindVertexArray(gpu_->mesh.vao.id());
  const auto drawn = drawVisibleChunks(chunks_, vp, cam, kNearM, [&](bool near) {
    glUniform1f(uniform(p, "uDetail"), near ? 1.0f : 0.0f);
  });
  glBindVertexArray(0);
  return drawn[0] + drawn[1];
}

} // namespace macchia::render
