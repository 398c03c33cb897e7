#include "render/building_renderer.hpp"

#include "geo/colour_space.hpp"
#include "render/gl_util.hpp"
#include "render/shader_sources.hpp"
#include "town/building_meshes.hpp"

#include <array>
#include <cmath>
#include <glm/gtc/type_ptr.hpp>
#include <string>

namespace macchia::render {

namespace {
// Position and normal interleaved: 6 floats a vertex.
MeshGpu upload(const town::UnitMesh& m) {
  std::vector<float> v;
  for (std::size_t k = 0; k < m.positions.size(); ++k)
    v.insert(v.end(), {m.positions[k][0], m.positions[k][1], m.positions[k][2], m.normals[k][0],
                       m.normals[k][1], m.normals[k][2]});
  return uploadMesh(v, m.indices, {3, 3});
}

glm::vec3 linear(const std::array<std::uint8_t, 3>& c) {
  return {geo::srgb8ToLinear(c[0]), geo::srgb8ToLinear(c[1]), geo::srgb8ToLinear(c[2])};
}
} // namespace

struct BuildingRenderer::Gpu {
  GlObject prog, shadowProg;
  MeshGpu box, roof;
  GlObject instances;
};

BuildingRenderer::BuildingRenderer(const std::vector<town::Building>& buildings)
    : gpu_(std::make_unique<Gpu>())
    , buildings_(buildings) {
  const std::string head = std::string("#version 420 core\n") + shaders::kCommon;
  gpu_->prog = makeProgram("building", (head + shaders::kBuildingVert).c_str(),
                           (head + shaders::kBuildingFrag).c_str());
  gpu_->shadowProg = makeProgram("building shadow", (head + shaders::kBuilding_shadowVert).c_str(),
                                 (head + shaders::kBuilding_shadowFrag).c_str());
  gpu_->box = upload(town::unitBox());
  gpu_->roof = upload(town::unitHipRoof());
  gpu_->instances = makeBuffer();
  for (const MeshGpu* m : {&gpu_->box, &gpu_->roof}) {
    glBindVertexArray(m->vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, gpu_->instances.id());
    for (int k = 0; k < 3; ++k) {
      glEnableVertexAttribArray(GLuint(3 + k));
      glVertexAttribPointer(GLuint(3 + k), 4, GL_FLOAT, GL_FALSE, 48,
                            reinterpret_cast<void*>(std::uintptr_t(16 * k)));
      glVertexAttribDivisor(GLuint(3 + k), 1);
    }
  }
  glBindVertexArray(0);
}

BuildingRenderer::~BuildingRenderer() = default;

std::size_t BuildingRenderer::drawShadows(const std::array<ShadowCascade, 2>& cascades,
                                          unsigned fbo, unsigned depthArray, int mapSize,
                                          const std::function<void(unsigned)>& common) {
  if (buildings_.empty()) return 0;
  std::size_t drawn = 0;
  beginShadowCasters(fbo, mapSize);
  const GLuint p = gpu_->shadowProg.id();
  glUseProgram(p);
  common(p);
  for (std::size_t ci = 0; ci < cascades.size(); ++ci) {
    const ShadowCascade& c = cascades[ci];
    // Boxes, then the tiled roofs over them: 12 floats each, as draw() lays them out.
    std::vector<float> boxes, roofs;
    for (const town::Building& b : buildings_) {
      const glm::dvec3 at(b.x, b.y, 0.5 * (b.baseM + b.eavesM));
      const double r =
          0.5 * std::hypot(double(b.widthM), double(b.depthM), double(b.eavesM - b.baseM)) + 1;
      if (glm::length(at - c.centre) > c.radiusM + r) continue;
      const float inst[12] = {
          b.x, b.y, b.baseM, b.eavesM, b.widthM, b.depthM, b.headingRad, float(b.ridgeM()),
          0,   0,   0,       0};
      boxes.insert(boxes.end(), inst, inst + 12);
      if (b.roof == town::Roof::Tiled) roofs.insert(roofs.end(), inst, inst + 12);
    }
    const std::size_t nb = boxes.size() / 12, nr = roofs.size() / 12;
    if (nb == 0) continue;
    boxes.insert(boxes.end(), roofs.begin(), roofs.end());
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depthArray, 0, GLint(ci));
    glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(glm::mat4(c.viewProj)));
    glBindBuffer(GL_ARRAY_BUFFER, gpu_->instances.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(boxes.size() * sizeof(float)), boxes.data(),
                 GL_STREAM_DRAW);
    glUniform1f(uniform(p, "uRoof"), 0.0f);
    glBindVertexArray(gpu_->box.vao.id());
    glDrawElementsInstancedBaseInstance(GL_TRIANGLES, gpu_->box.count, GL_UNSIGNED_INT, nullptr,
                                        GLsizei(nb), 0);
    if (nr) {
      glUniform1f(uniform(p, "uRoof"), 1.0f);
      glBindVertexArray(gpu_->roof.vao.id());
      glDrawElementsInstancedBaseInstance(GL_TRIANGLES, gpu_->roof.count, GL_UNSIGNED_INT, nullptr,
                                          GLsizei(nr), GLuint(nb));
    }
    drawn += nb;
  }
  endShadowCasters();
  glBindVertexArray(0);
  return drawn;
}

BuildingStats BuildingRenderer::draw(const glm::dvec3& cam, const glm::dmat4& vp,
                                     const std::function<void(unsigned)>& common,
                                     unsigned colourMap) {
  BuildingStats st;
  if (buildings_.empty()) return st;
  // Instances: near boxes, near tiled roofs, far boxes (their tops in the roof's colour).
  std::vector<float> nearBox, nearRoof, farFlat, farTiled;
  const glm::dmat4 m = glm::transpose(vp);
  const glm::dvec4 planes[5] = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] - m[2]};
  std::array<glm::vec3, town::kWallColours.size()> walls;
  for (std::size_t k = 0; k < walls.size(); ++k)
    walls[k] = linear(town::kWallColours[k]);
  for (const town::Building& b : buildings_) {
    const glm::dvec3 c(b.x, b.y, 0.5 * (b.baseM + b.eavesM));
    const double r =
        0.5 * std::hypot(double(b.widthM), double(b.depthM), double(b.eavesM - b.baseM)) + 1;
    bool visible = true;
    for (const auto& pl : planes)
      if (pl.x * c.x + pl.y * c.y + pl.z * c.z + pl.w < -r * glm::length(glm::dvec3(pl)))
        visible = false;
    if (!visible) continue;
    const bool near = glm::length(c - cam) < kNearM;
    const glm::vec3& w = walls[b.wall];
    const float look = float(b.storeys) + 0.01f * float(b.storeyDm); // building.vert unpacks it
    const float inst[12] = {b.x,      b.y,      b.baseM,      b.eavesM,
                            b.widthM, b.depthM, b.headingRad, float(b.ridgeM()),
                            w.r,      w.g,      w.b,          look};
    const bool tiled = b.roof == town::Roof::Tiled;
    auto& box = near ? nearBox : (tiled ? farTiled : farFlat);
    box.insert(box.end(), inst, inst + 12);
    if (near && tiled) nearRoof.insert(nearRoof.end(), inst, inst + 12);
    ++(near ? st.near : st.far);
  }
  std::vector<float> all;
  const std::size_t nb = nearBox.size() / 12, nr = nearRoof.size() / 12, ff = farFlat.size() / 12,
                    ft = farTiled.size() / 12;
  all.reserve(nearBox.size() + nearRoof.size() + farFlat.size() + farTiled.size());
  for (const auto* v : {&nearBox, &nearRoof, &farFlat, &farTiled})
    all.insert(all.end(), v->begin(), v->end());
  if (all.empty()) return st;
  glBindBuffer(GL_ARRAY_BUFFER, gpu_->instances.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(all.size() * sizeof(float)), all.data(), GL_STREAM_DRAW);
  const GLuint p = gpu_->prog.id();
  common(p);
  glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(glm::mat4(vp)));
  const glm::vec3 tiles = linear(town::kTerracotta), terrace = linear(town::kTerrace);
  glUniform3fv(uniform(p, "uTiles"), 1, glm::value_ptr(tiles));
  glActiveTexture(GL_TEXTURE2);
  glBindTexture(GL_TEXTURE_2D, colourMap);
  glUniform1i(uniform(p, "uColourMap"), 2);
  glEnable(GL_CULL_FACE);
  auto drawRange = [&](const MeshGpu& mesh, std::size_t first, std::size_t count, bool roof,
                       bool detail, const glm::vec3& top) {
    if (count == 0) return;
    glUniform1f(uniform(p, "uRoof"), roof ? 1.0f : 0.0f);
    glUniform1f(uniform(p, "uDetail"), detail ? 1.0f : 0.0f);
    glUniform3fv(uniform(p, "uRoofTop"), 1, glm::value_ptr(top));
    glBindVertexArray(mesh.vao.id());
    glDrawElementsInstancedBaseInstance(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr,
                                        GLsizei(count), GLuint(first));
  };
  drawRange(gpu_->box, 0, nb, false, true, terrace);
  drawRange(gpu_->roof, nb, nr, true, true, tiles);
  drawRange(gpu_->box, nb + nr, ff, false, false, terrace);
  drawRange(gpu_->box, nb + nr + ff, ft, false, false, tiles);
  glBindVertexArray(0);
  return st;
}

} // namespace macchia::render
