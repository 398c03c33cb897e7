#include "render/cover_renderer.hpp"

#include "geo/noise.hpp"
#include "models/plant_models.hpp"
#include "models/plant_textures.hpp"
#include "render/gl_util.hpp"
#include "render/region_pager.hpp"
#include "render/shader_sources.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <glm/gtc/type_ptr.hpp>
#include <map>

namespace macchia::render {

namespace {
std::string src(const char* body) {
  return std::string("#version 420 core\n") + shaders::kCommon + shaders::kCover_common + body;
}
std::string fragSrc(const char* body) {
  return std::string("#version 420 core\n") + shaders::kCommon + shaders::kCover_common +
         shaders::kDither + shaders::kLeaf_coverage + body;
}
constexpr int kImpostor = 128;

// A plant instance: x, y, scale (its height over the model's), rotation,
// fade, and its width against its height (its crown over the model's, over
// the scale): crowns vary apart from heights.
constexpr int kInstanceFloats = 6;

// Binds `vao` with the plant instances of `buffer` as attributes 3 (x, y,
// scale, rotation) and 4 (fade, width), one per instance, 24 bytes each.
void bindPlantInstances(GLuint vao, GLuint buffer) {
  constexpr GLsizei stride = kInstanceFloats * sizeof(float);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride, nullptr);
  glVertexAttribDivisor(3, 1);
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(16));
  glVertexAttribDivisor(4, 1);
}

using models::instanceScale;
int variantOf(const scatter::PlacedPlant& p) {
  return models::variantOfDeg(p.rotationDeg);
}

// A vertex array with the unit quad as attribute 0, left bound (billboards and
// impostors add their instance attributes).
GlObject quadArray(GLuint quad) {
  GlObject vao = makeVertexArray();
  glBindVertexArray(vao.id());
  glBindBuffer(GL_ARRAY_BUFFER, quad);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 8, nullptr);
  return vao;
}

// A grass region on the GPU: its instances (x, y, scale, layer as floats).
struct GrassRegionGpu {
  GlObject vao, instances;
  GLsizei count = 0;
  std::size_t bytes = 0;
};
} // namespace

struct CoverRenderer::Gpu {
  GlObject grassProg, plantProg, impostorProg;
  GLuint height = 0;
  glm::vec4 rect;
  // The cover near the camera, paged in region by region.
  std::unique_ptr<RegionPager> pager;
  std::vector<int> grassSpecies;          // grass index -> species index
  std::map<int, GrassRegionGpu> grassGpu; // regions within the grass distance
  GlObject grassQuad, grassTextures;
  bool hasGrass = false;
  std::vector<int> grassLayerOf; // species index -> texture layer
  std::vector<glm::vec2> heightRange;
  double groundMin = 0, groundMax = 0;
  // High cover: per species, per variant, per mesh LOD.
  struct SpeciesGpu {
    int species = -1;
    std::vector<std::array<MeshGpu, 3>> variants;
    glm::vec2 size{1, 1};
    double heightM = 1, crownM = 1; // the size the model is made at
    int layer = 0;
    float textureLayer = 1; // its bark in plantTextures, its leaves the next
  };
  std::vector<SpeciesGpu> high;
  std::vector<int> highOf; // species index -> entry in `high`, -1 for grass
  GlObject instanceBuffer, impostorVao, impostors, plantTextures;
  GlObject shadowProg, shadowBuffer;
};

CoverRenderer::CoverRenderer(const SceneBundle& scene, unsigned heightTexture,
                             const glm::vec4& rect, bool streaming)
    : scene_(scene)
    , streaming_(streaming)
    , gpu_(std::make_unique<Gpu>()) {
  auto& g = *gpu_;
  g.height = heightTexture;
  g.rect = rect;
  g.groundMin = 1e9, g.groundMax = -1e9;
  for (float v : scene.elevationM.values())
    g.groundMin = std::min(g.groundMin, double(v)), g.groundMax = std::max(g.groundMax, double(v));
  g.groundMax += 20;
  g.grassProg =
      makeProgram("grass", src(shaders::kGrassVert).c_str(), fragSrc(shaders::kGrassFrag).c_str());
  g.plantProg =
      makeProgram("plant", src(shaders::kPlantVert).c_str(), fragSrc(shaders::kPlantFrag).c_str());
  g.impostorProg = makeProgram("impostor", src(shaders::kImpostorVert).c_str(),
                               fragSrc(shaders::kImpostorFrag).c_str());
  g.shadowProg = makeProgram("plant shadow", src(shaders::kShadowVert).c_str(),
                             fragSrc(shaders::kShadowFrag).c_str());
  g.shadowBuffer = makeBuffer();

  // --- grass ---
  g.grassLayerOf.assign(scene.species.size(), -1);
  std::vector<io::Image8> textures;
  for (std::size_t i = 0; i < scene.species.size(); ++i) {
    const auto& d = scene.species[i].def;
    if (d.highCover()) continue;
    g.grassLayerOf[i] = int(textures.size());
    textures.push_back(models::makeGrassTexture(d, models::modelSeed(d.name)));
    g.heightRange.emplace_back(float(d.heightMinM), float(d.heightMaxM));
  }
  const float quad[8] = {0, 0, 1, 0, 0, 1, 1, 1};
  g.grassQuad = makeBuffer();
  glBindBuffer(GL_ARRAY_BUFFER, g.grassQuad.id());
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  if (!textures.empty()) {
    g.hasGrass = true;
    std::vector<const std::uint8_t*> layers;
    for (const auto& t : textures)
      layers.push_back(t.pixels.data());
    g.grassTextures = textureArray(textures[0].width, textures[0].height, layers, 4, true);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // --- the cover near the camera: from the bundle's files, or from memory ---
  if (scene.cover) {
    g.grassSpecies = scene.cover->grassSpecies();
    const auto reader = scene.cover;
    g.pager = std::make_unique<RegionPager>(
        reader->regions(), settings.maxDistanceM,
        [reader](int r) {
          return RegionCover{reader->grass(r), reader->plants(r)};
        },
        streaming);
  } else {
    g.grassSpecies = scene.grass.species;
    // loadBundle's plants come region by region: each region is a range.
    const scatter::RegionGrid& rg = scene.grass.regions.count() > 0
                                        ? scene.grass.regions
                                        : scatter::RegionGrid::over(scene.grid, 128.0);
    auto first = std::make_shared<std::vector<std::size_t>>(std::size_t(rg.count()) + 1, 0);
    for (const auto& p : scene.plants)
      ++(*first)[std::size_t(rg.indexOf(p.x, p.y)) + 1];
    for (std::size_t r = 1; r < first->size(); ++r)
      (*first)[r] += (*first)[r - 1];
    const SceneBundle* s = &scene;
    g.pager = std::make_unique<RegionPager>(
        rg, settings.maxDistanceM,
        [s, first](int r) {
          RegionCover c;
          if (std::size_t(r) < s->grass.perRegion.size())
            c.grass = s->grass.perRegion[std::size_t(r)];
          c.plants.assign(s->plants.begin() + std::ptrdiff_t((*first)[std::size_t(r)]),
                          s->plants.begin() + std::ptrdiff_t((*first)[std::size_t(r) + 1]));
          return c;
        },
        false);
  }

  // --- high cover: models in kVariants variants at 3 LODs + an impostor baked
  // from the first variant's LOD 0; their bark and leaves in one texture array ---
  g.highOf.assign(scene.species.size(), -1);
  std::vector<io::Image8> plantLayers;
  io::Image8 white{models::kPlantTextureSize, models::kPlantTextureSize, 4,
                   std::vector<std::uint8_t>(std::size_t(models::kPlantTextureSize) *
                                                 models::kPlantTextureSize * 4,
                                             255)};
  plantLayers.push_back(white);
  for (std::size_t i = 0; i < scene.species.size(); ++i) {
    const auto& sp = scene.species[i];
    if (!sp.def.highCover()) continue;
    const auto archetype = models::archetypeOf(sp.model, sp.def);
    Gpu::SpeciesGpu s;
    s.species = int(i);
    s.layer = int(g.high.size());
    s.textureLayer = float(plantLayers.size());
    auto tex = models::makePlantTextures(archetype, models::modelSeed(sp.def.name));
    plantLayers.push_back(tex.bark.pixels.empty() ? white : std::move(tex.bark));
    plantLayers.push_back(tex.leaves.pixels.empty() ? white : std::move(tex.leaves));
    for (int variant = 0; variant < models::kVariants; ++variant) {
      const auto model =
          models::makePlantModel(sp.def, archetype, models::modelSeed(sp.def.name), variant);
      s.heightM = model.heightM;
      s.crownM = model.radiusM;
      s.size = {float(2.2 * model.radiusM), float(1.05 * model.heightM)};
      std::array<MeshGpu, 3> lods;
      for (std::size_t l = 0; l < 3; ++l) {
        const auto& lod = model.lods[l];
        std::vector<float> v;
        v.reserve(lod.positions.size() * 12);
        for (std::size_t k = 0; k < lod.positions.size(); ++k) {
          const auto& p = lod.positions[k];
          const auto& n = lod.normals[k];
          const auto& c = lod.colours[k];
          const auto& t = lod.uvs[k];
          v.insert(v.end(), {p[0], p[1], p[2], n[0], n[1], n[2], c[0] / 255.0f, c[1] / 255.0f,
                             c[2] / 255.0f, t[0], t[1], float(lod.materials[k])});
        }
        // Position, normal, colour, then (u, v, material) at 5: 3 and 4 are the instance's.
        lods[l] = uploadMesh(v, lod.indices, {3, 3, 3, 3}, {0, 1, 2, 5});
      }
      s.variants.push_back(std::move(lods));
    }
    g.highOf[i] = int(g.high.size());
    g.high.push_back(std::move(s));
  }
  {
    std::vector<const std::uint8_t*> layers;
    for (const auto& t : plantLayers)
      layers.push_back(t.pixels.data());
    g.plantTextures =
        textureArray(models::kPlantTextureSize, models::kPlantTextureSize, layers, 4, true);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
  g.instanceBuffer = makeBuffer();
  // Instance attributes for every mesh VAO and the impostor VAO (set per draw offset).
  g.impostorVao = quadArray(g.grassQuad.id());
  glBindVertexArray(0);
  if (!g.high.empty()) {
    // Bake impostors: each model's side view, one layer each.
    g.impostors = makeTexture();
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.impostors.id());
    glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1 + int(std::log2(kImpostor)), GL_SRGB8_ALPHA8, kImpostor,
                   kImpostor, GLsizei(g.high.size()));
    GlObject bake = makeProgram("impostor bake", src(shaders::kBakeVert).c_str(),
                                fragSrc(shaders::kBakeFrag).c_str());
    GlObject fbo = makeFramebuffer(), depth = makeRenderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth.id());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, kImpostor, kImpostor);
    GLint prevFbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prevFbo);
    GLint vp[4];
    glGetIntegerv(GL_VIEWPORT, vp);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id());
    glViewport(0, 0, kImpostor, kImpostor);
    glUseProgram(bake.id());
    glActiveTexture(GL_TEXTURE6);
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.plantTextures.id());
    glUniform1i(uniform(bake.id(), "uPlantTextures"), 6);
    glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
    glEnable(GL_FRAMEBUFFER_SRGB);
    for (std::size_t s = 0; s < g.high.size(); ++s) {
      glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, g.impostors.id(), 0,
                                GLint(s));
      glClearColor(0, 0, 0, 0);
      glClearDepth(1.0);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      glEnable(GL_DEPTH_TEST);
      glDepthFunc(GL_LESS);
      glDisable(GL_CULL_FACE);
      glUniform2f(uniform(bake.id(), "uSize"), g.high[s].size.x, g.high[s].size.y);
      glUniform1f(uniform(bake.id(), "uLayerBase"), g.high[s].textureLayer);
      glBindVertexArray(g.high[s].variants[0][0].vao.id());
      glDrawElements(GL_TRIANGLES, g.high[s].variants[0][0].count, GL_UNSIGNED_INT, nullptr);
    }
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.impostors.id());
    glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prevFbo));
    glViewport(vp[0], vp[1], vp[2], vp[3]);
    glBindVertexArray(0);
  }
}

CoverRenderer::~CoverRenderer() = default;

std::size_t CoverRenderer::drawShadows(const glm::dvec3& cam,
                                       const std::array<ShadowCascade, 2>& cascades, unsigned fbo,
                                       unsigned depthArray, int mapSize,
                                       const std::function<void(unsigned)>& common, bool complete) {
  auto& g = *gpu_;
  if (g.high.empty()) return 0;
  g.pager->setReach(std::max(settings.maxDistanceM, settings.grassDistanceM));
  g.pager->update(cam.x, cam.y);
  if (!streaming_ || complete) g.pager->wait();
  const int levels = 4;
  std::size_t drawn = 0;
  beginShadowCasters(fbo, mapSize);
  glUseProgram(g.shadowProg.id());
  common(g.shadowProg.id());
  glUniform4fv(uniform(g.shadowProg.id(), "uRect"), 1, glm::value_ptr(g.rect));
  glActiveTexture(GL_TEXTURE5);
  glBindTexture(GL_TEXTURE_2D, g.height);
  glUniform1i(uniform(g.shadowProg.id(), "uHeight"), 5);
  glActiveTexture(GL_TEXTURE6);
  glBindTexture(GL_TEXTURE_2D_ARRAY, g.plantTextures.id());
  glUniform1i(uniform(g.shadowProg.id(), "uPlantTextures"), 6);
  glUniform2f(uniform(g.shadowProg.id(), "uWind"), float(settings.windTimeS),
              float(settings.windStrength));
  for (std::size_t ci = 0; ci < cascades.size(); ++ci) {
    const ShadowCascade& c = cascades[ci];
    glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, depthArray, 0, GLint(ci));
    // Per (species, variant, mesh LOD): the instances, fade whole.
    const std::size_t K = models::kVariants;
    std::vector<std::vector<float>> inst(g.high.size() * K * 3);
    for (const auto& [region, cover] : g.pager->resident())
      for (const scatter::PlacedPlant& p : cover->plants) {
        const int sp = p.species;
        if (sp < 0 || std::size_t(sp) >= g.highOf.size() || g.highOf[std::size_t(sp)] < 0) continue;
        const glm::dvec3 at(p.x, p.y, p.z + 0.5 * p.heightM);
        const double reach = c.radiusM + std::max(p.radiusM, p.heightM) + 30.0;
        if (glm::length(at - c.centre) > reach) continue;
        const LodChoice ch = chooseLod(glm::length(at - cam), p.heightM, levels, settings);
        // Plants drawn at the coarsest mesh or as billboards are too far for
        // their shadows to show (a 2 m shrub past 80 m, a 12 m pine past
        // 480 m): in a thicket they would be tens of thousands of casters.
        if (ch.lodA < 0 || ch.lodA > 1) continue;
        auto& gs = g.high[std::size_t(g.highOf[std::size_t(sp)])];
        auto& v = inst[(std::size_t(gs.layer) * K + std::size_t(variantOf(p))) * 3 +
                       std::size_t(ch.lodA)];
        const auto [scale, wide] = instanceScale(p.heightM, p.radiusM, gs.heightM, gs.crownM);
        v.insert(v.end(),
                 {float(p.x), float(p.y), scale, float(p.rotationDeg * M_PI / 180.0), 1.0f, wide});
      }
    std::vector<float> all;
    std::vector<std::array<GLsizei, 2>> ranges;
    for (const auto& v : inst) {
      ranges.push_back(
          {GLsizei(all.size() / kInstanceFloats), GLsizei(v.size() / kInstanceFloats)});
      all.insert(all.end(), v.begin(), v.end());
    }
    if (all.empty()) continue;
    const glm::mat4 vp(c.viewProj);
    glUniformMatrix4fv(uniform(g.shadowProg.id(), "uViewProj"), 1, GL_FALSE, glm::value_ptr(vp));
    glBindBuffer(GL_ARRAY_BUFFER, g.shadowBuffer.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(all.size() * 4), all.data(), GL_STREAM_DRAW);
    for (std::size_t s = 0; s < g.high.size(); ++s) {
      glUniform1f(uniform(g.shadowProg.id(), "uModelHeight"), float(g.high[s].heightM));
      glUniform1f(uniform(g.shadowProg.id(), "uLayerBase"), g.high[s].textureLayer);
      for (std::size_t k = 0; k < K; ++k)
        for (std::size_t l = 0; l < 3; ++l) {
          const auto [first, count] = ranges[(s * K + k) * 3 + l];
          if (!count) continue;
          // The coarsest mesh casts for every LOD: a shadow needs the
          // crown's outline, not its twigs.
          const MeshGpu& mesh = g.high[s].variants[k][2];
          bindPlantInstances(mesh.vao.id(), g.shadowBuffer.id());
          glDrawElementsInstancedBaseInstance(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr,
                                              count, GLuint(first));
          drawn += std::size_t(count);
        }
    }
  }
  endShadowCasters();
  glBindVertexArray(0);
  return drawn;
}

CoverStats CoverRenderer::draw(const glm::dvec3& cam, const glm::dmat4& vp,
                               const std::function<void(unsigned)>& common, bool complete) {
  auto& g = *gpu_;
  CoverStats st;
  const glm::mat4 vpf(vp);
  auto bindHeight = [&](GLuint p) {
    common(p);
    glUniformMatrix4fv(uniform(p, "uViewProj"), 1, GL_FALSE, glm::value_ptr(vpf));
    glUniform4fv(uniform(p, "uRect"), 1, glm::value_ptr(g.rect));
    glActiveTexture(GL_TEXTURE5);
    glBindTexture(GL_TEXTURE_2D, g.height);
    glUniform1i(uniform(p, "uHeight"), 5);
  };

  auto uploadGrass = [&](int region, const std::vector<scatter::GrassInstance>& grass) {
    const scatter::RegionGrid& rg = g.pager->regions();
    const double step = rg.regionM / scatter::GrassInstance::kSteps;
    const double x0 = rg.x0(region % rg.cols), y1 = rg.y1(region / rg.cols);
    std::vector<float> inst;
    inst.reserve(grass.size() * 4);
    for (const auto& gi : grass) {
      const int k = gi.grassIndex();
      const int s = std::size_t(k) < g.grassSpecies.size() ? g.grassSpecies[std::size_t(k)] : -1;
      const int layer =
          s >= 0 && std::size_t(s) < g.grassLayerOf.size() ? g.grassLayerOf[std::size_t(s)] : -1;
      if (layer < 0) continue;
      inst.insert(inst.end(), {float(x0 + (gi.u() + 0.5) * step), float(y1 - (gi.v() + 0.5) * step),
                               gi.scale(), float(layer)});
    }
    GrassRegionGpu out;
    out.count = GLsizei(inst.size() / 4);
    out.bytes = inst.size() * sizeof(float);
    out.vao = quadArray(g.grassQuad.id());
    out.instances = makeBuffer();
    glBindBuffer(GL_ARRAY_BUFFER, out.instances.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(inst.size() * 4), inst.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
    glVertexAttribDivisor(1, 1);
    glBindVertexArray(0);
    return out;
  };

  // The regions within reach: read now (offscreen) or as they come (streaming).
  g.pager->setReach(std::max(settings.maxDistanceM, settings.grassDistanceM));
  g.pager->update(cam.x, cam.y);
  if (!streaming_ || complete) g.pager->wait();
  const auto& resident = g.pager->resident();

  // High cover: per plant its LOD(s), then one instanced draw per (species,
  // variant, LOD); the billboards per species.
  const int levels = 4; // three meshes and the impostor
  const std::size_t K = models::kVariants;
  // Each with its distance: drawn nearest first, so the depth test spares
  // the cards hidden behind the first crowns.
  std::vector<std::vector<std::pair<float, std::array<float, kInstanceFloats>>>> inst(
      g.high.size() * K * levels);
  st.instancesPerLod.assign(levels, 0);
  const glm::dmat4 m = glm::transpose(vp);
  const glm::dvec4 planes[5] = {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1], m[3] - m[2]};
  for (const auto& [region, cover] : resident)
    for (const scatter::PlacedPlant& p : cover->plants) {
      const int sp = p.species;
      if (sp < 0 || std::size_t(sp) >= g.highOf.size() || g.highOf[std::size_t(sp)] < 0) continue;
      const glm::dvec3 c(p.x, p.y, p.z + 0.5 * p.heightM);
      const double r = std::max(p.radiusM, 0.5 * p.heightM) + 1.0;
      bool visible = true;
      for (const auto& pl : planes)
        if (pl.x * c.x + pl.y * c.y + pl.z * c.z + pl.w < -r * glm::length(glm::dvec3(pl)))
          visible = false;
      if (!visible) continue;
      const double d = glm::length(c - cam);
      const LodChoice ch = chooseLod(d, p.heightM, levels, settings);
      auto& gs = g.high[std::size_t(g.highOf[std::size_t(sp)])];
      const auto [scale, wide] = instanceScale(p.heightM, p.radiusM, gs.heightM, gs.crownM);
      const float rot = float(p.rotationDeg * M_PI / 180.0);
      const std::size_t base = (std::size_t(gs.layer) * K + std::size_t(variantOf(p))) * levels;
      auto add = [&](int lod, float fade) {
        // The billboards are baked from the first variant: one list per species.
        auto& v = inst[lod < 3 ? base + std::size_t(lod)
                               : std::size_t(gs.layer) * K * levels + std::size_t(lod)];
        v.push_back({float(d), {float(p.x), float(p.y), scale, rot, fade, wide}});
        ++st.instancesPerLod[std::size_t(lod)];
      };
      if (ch.lodA >= 0 && ch.fadeA > 0) add(ch.lodA, ch.fadeA);
      if (ch.lodB >= 0 && ch.fadeB > 0) add(ch.lodB, -ch.fadeB);
    }
  std::vector<float> all;
  std::vector<std::pair<GLuint, GLsizei>> ranges;
  for (auto& v : inst) {
    std::stable_sort(v.begin(), v.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    ranges.emplace_back(GLuint(all.size() / kInstanceFloats), GLsizei(v.size()));
    for (const auto& [d, f] : v)
      all.insert(all.end(), f.begin(), f.end());
  }
  if (!all.empty()) {
    glBindBuffer(GL_ARRAY_BUFFER, g.instanceBuffer.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(all.size() * 4), all.data(), GL_STREAM_DRAW);
    auto instanceAttribs = [&](GLuint vao) { bindPlantInstances(vao, g.instanceBuffer.id()); };
    // Leaf cards are seen from both sides; their cut-outs go to coverage.
    glDisable(GL_CULL_FACE);
    glEnable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    const GLuint pp = g.plantProg.id();
    bindHeight(pp);
    glActiveTexture(GL_TEXTURE6);
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.plantTextures.id());
    glUniform1i(uniform(pp, "uPlantTextures"), 6);
    glUniform2f(uniform(pp, "uWind"), float(settings.windTimeS), float(settings.windStrength));
    // The finest LOD of every species first: the nearest crowns hide the most.
    for (std::size_t l = 0; l < 3; ++l)
      for (std::size_t s = 0; s < g.high.size(); ++s) {
        glUniform1f(uniform(pp, "uModelHeight"), float(g.high[s].heightM));
        glUniform1f(uniform(pp, "uLayerBase"), g.high[s].textureLayer);
        for (std::size_t k = 0; k < K; ++k) {
          const auto [first, count] = ranges[(s * K + k) * levels + l];
          if (!count) continue;
          const MeshGpu& mesh = g.high[s].variants[k][l];
          instanceAttribs(mesh.vao.id());
          glDrawElementsInstancedBaseInstance(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr,
                                              count, first);
        }
      }
    glDisable(GL_SAMPLE_ALPHA_TO_COVERAGE);
    glDisable(GL_CULL_FACE);
    bindHeight(g.impostorProg.id());
    glActiveTexture(GL_TEXTURE6);
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.impostors.id());
    glUniform1i(uniform(g.impostorProg.id(), "uImpostors"), 6);
    instanceAttribs(g.impostorVao.id());
    for (std::size_t s = 0; s < g.high.size(); ++s) {
      const auto [first, count] = ranges[s * K * levels + 3];
      if (!count) continue;
      glUniform2f(uniform(g.impostorProg.id(), "uSize"), g.high[s].size.x, g.high[s].size.y);
      glUniform1f(uniform(g.impostorProg.id(), "uLayer"), float(s));
      glDrawArraysInstancedBaseInstance(GL_TRIANGLE_STRIP, 0, 4, count, first);
    }
  }

  // Grass: whole regions, by one distance and one frustum test each; a
  // region's instances go to the GPU when it first shows and leave when it is
  // out of reach.
  if (g.hasGrass) {
    const auto& rg = g.pager->regions();
    const auto regions = visibleGrassRegions(rg, cam, vp, g.groundMin, g.groundMax, settings);
    for (auto it = g.grassGpu.begin(); it != g.grassGpu.end();)
      if (!resident.count(it->first) ||
          std::hypot(rg.x0(it->first % rg.cols) + 0.5 * rg.regionM - cam.x,
                     rg.y1(it->first / rg.cols) - 0.5 * rg.regionM - cam.y) >
              1.25 * settings.grassDistanceM + rg.regionM)
        it = g.grassGpu.erase(it);
      else
        ++it;
    bindHeight(g.grassProg.id());
    const GLuint gp = g.grassProg.id();
    glUniform2fv(uniform(gp, "uHeightRange"), GLsizei(g.heightRange.size()),
                 glm::value_ptr(g.heightRange[0]));
    glUniform1f(uniform(gp, "uDistance"), float(settings.grassDistanceM));
    glUniform1f(uniform(gp, "uFade"), float(settings.grassFadeM));
    glActiveTexture(GL_TEXTURE7);
    glBindTexture(GL_TEXTURE_2D_ARRAY, g.grassTextures.id());
    glUniform1i(uniform(gp, "uGrass"), 7);
    for (int r : regions) {
      const auto res = resident.find(r);
      if (res == resident.end()) continue; // not read yet (streaming)
      auto gpu = g.grassGpu.find(r);
      if (gpu == g.grassGpu.end())
        gpu = g.grassGpu.emplace(r, uploadGrass(r, res->second->grass)).first;
      const GLsizei n = gpu->second.count;
      if (!n) continue;
      glBindVertexArray(gpu->second.vao.id());
      glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, n);
      ++st.grassRegions;
      st.billboards += std::size_t(n);
    }
  }
  const PagerStats ps = g.pager->stats();
  st.residentRegions = ps.resident;
  st.pendingRegions = ps.pending;
  st.residentBytes = ps.bytes;
  for (const auto& [r, gpu] : g.grassGpu)
    st.grassGpuBytes += gpu.bytes;
  glBindVertexArray(0);
  return st;
}

} // namespace macchia::render
