#include "render/renderer.hpp"

#include "geo/atmosphere.hpp"
#include "geo/colour_space.hpp"
#include "geo/horizon.hpp"
#include "render/building_renderer.hpp"
#include "render/cover_renderer.hpp"
#include "render/footprint_renderer.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/road_renderer.hpp"
#include "render/shader_sources.hpp"
#include "render/shadow_cascades.hpp"
#include "texturing/light_model.hpp"
#include "texturing/texture.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <glm/gtc/type_ptr.hpp>
#include <optional>
#include <stdexcept>
#include <string>

namespace macchia::render {

using bundle::TileData;
using bundle::TileLodData;

namespace {

// A tile's LODs on the GPU: the coarsest always, the finer ones while they are
// drawn (uploaded when first chosen, dropped after kTileLodIdleFrames unused).
struct TileGpu {
  std::vector<std::optional<MeshGpu>> lods;
  std::vector<std::uint64_t> lastUsed; // frame number
};
constexpr std::uint64_t kTileLodIdleFrames = 120;
// The viewer uploads at most this many LOD meshes a frame and draws the finest
// one it has meanwhile; offscreen frames upload what they need.
constexpr int kStreamingUploadsPerFrame = 8;

std::size_t meshBytes(const TileLodData& l) {
  return l.vertices.size() * sizeof(float) + l.indices.size() * sizeof(std::uint32_t);
}

std::string withCommon(const char* body) {
  return std::string("#version 410 core\n") + shaders::kCommon + body;
}

GlObject texture2d(int w, int h, int channels, const void* data, GLenum internal, GLenum format,
                   GLenum type, bool mipmaps, GLenum wrap) {
  GlObject t = makeTexture();
  glBindTexture(GL_TEXTURE_2D, t.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GLint(internal), w, h, 0, format, type, data);
  (void)channels;
  if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GLint(wrap));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GLint(wrap));
  return t;
}

void bindTexture(int unit, GLenum target, const GlObject& t) {
  glActiveTexture(GLenum(GL_TEXTURE0 + unit));
  glBindTexture(target, t.id());
}

GlObject texture3d(int w, int h, int d, const void* rgb) {
  GlObject t = makeTexture();
  glBindTexture(GL_TEXTURE_3D, t.id());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB16F, w, h, d, 0, GL_RGB, GL_FLOAT, rgb);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
  return t;
}

// Frustum planes (a, b, c, d) from a view-projection matrix with [0, 1] depth.
std::array<glm::dvec4, 5> frustumPlanes(const glm::dmat4& vp) {
  const glm::dmat4 m = glm::transpose(vp);
  return {m[3] + m[0], m[3] - m[0], m[3] + m[1], m[3] - m[1],
          m[3] - m[2]}; // left, right, bottom, top, near
}

bool boxVisible(const std::array<glm::dvec4, 5>& planes, const std::array<float, 3>& lo,
                const std::array<float, 3>& hi) {
  for (const auto& p : planes) {
    const glm::dvec3 v(p.x >= 0 ? hi[0] : lo[0], p.y >= 0 ? hi[1] : lo[1],
                       p.z >= 0 ? hi[2] : lo[2]);
    if (p.x * v.x + p.y * v.y + p.z * v.z + p.w < 0) return false;
  }
  return true;
}

} // namespace

struct Renderer::Gpu {
  GlObject terrain, sky, sea, heightProg, heightTex, heightFbo;
  std::unique_ptr<CoverRenderer> cover;
  std::unique_ptr<BuildingRenderer> buildings;
  std::unique_ptr<FootprintRenderer> footprints;
  std::unique_ptr<RoadRenderer> roads;
  std::vector<TileGpu> tiles;
  std::uint64_t frame = 0;
  std::size_t terrainBytes = 0; // tile meshes on the GPU
  GlObject splat, ground, colourMap, shore, emptyVao, seaVao, seaVbo;
  // Each lake's surface at its level.
  struct Lake {
    GlObject vao, vbo;
    GLsizei count = 0;
    float levelM = 0;
  };
  std::vector<Lake> lakes;
  // The terrain's shadow for the sun it was computed for, and its sky view.
  GlObject sunSeen, skySeen;
  double seenAzimuthDeg = NAN, seenElevationDeg = NAN;
  // The air (geo/atmosphere.hpp) and its tables for the sun and the camera
  // height they were baked for.
  std::unique_ptr<geo::Atmosphere> air;
  GlObject skyView, airIn, airT;
  geo::SkyTables airGrid;
  double airAzimuthDeg = NAN, airElevationDeg = NAN, airAltitudeM = NAN;
  int textureCount = 0;
  std::vector<glm::vec3> textureMeans; // linear, what the splat's detail is tinted from
  // The plants' shadow cascades: a depth texture array (one layer each) and
  // its framebuffer; a lit 1 x 1 stand-in when shadows are off.
  GlObject shadowDepth, shadowFbo, shadowLit;
  GpuTimer timer;
};

namespace {
constexpr int kShadowMapSize = 2048;

// A depth texture array for shadow lookups: compared (1 where the reference is
// nearer the sun), filtered, and lit outside.
GlObject shadowArray(int size, const float* depth) {
  GlObject t = makeTexture();
  glBindTexture(GL_TEXTURE_2D_ARRAY, t.id());
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, 1, GL_DEPTH_COMPONENT32F, size, size, 2);
  if (depth)
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, 0, size, size, 2, GL_DEPTH_COMPONENT, GL_FLOAT,
                    depth);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_BORDER);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_BORDER);
  const float lit[4] = {1, 1, 1, 1};
  glTexParameterfv(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_BORDER_COLOR, lit);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  return t;
}
} // namespace

Lighting sceneLighting(const SceneBundle& scene) {
  Lighting l;
  l.visibilityM = scene.visibilityM;
  if (scene.sun) {
    l.sunAzimuthDeg = scene.sun->azimuthDeg;
    l.sunElevationDeg = scene.sun->elevationDeg;
  }
  return l;
}

Lighting lightingAt(const SceneBundle& scene, const geo::UtcTime& t) {
  const geo::LonLat c = scene.centreLonLat();
  const geo::SunPosition sun = geo::sunPosition(t, c.lat, c.lon);
  Lighting l;
  l.sunAzimuthDeg = sun.azimuthDeg;
  l.sunElevationDeg = sun.elevationDeg;
  l.visibilityM = scene.visibilityM;
  return l;
}

Renderer::Renderer(const SceneBundle& scene, std::optional<Lighting> lighting, bool streaming)
    : scene_(scene)
    , lighting_(lighting ? *lighting : sceneLighting(scene))
    , gpu_(std::make_unique<Gpu>()) {
  if (epoxy_gl_version() < 45 && !epoxy_has_gl_extension("GL_ARB_clip_control"))
    throw std::runtime_error(
        "render: OpenGL 4.5 (or ARB_clip_control) is needed for reversed depth");
  gpu_->terrain = makeProgram("terrain", withCommon(shaders::kTerrainVert).c_str(),
                              withCommon(shaders::kTerrainFrag).c_str());
  gpu_->sky = makeProgram("sky", withCommon(shaders::kSkyVert).c_str(),
                          withCommon(shaders::kSkyFrag).c_str());
  gpu_->sea = makeProgram("sea", withCommon(shaders::kSeaVert).c_str(),
                          withCommon(shaders::kSeaFrag).c_str());
  streaming_ = streaming;
  for (const TileData& t : scene.tiles) {
    TileGpu g;
    g.lods.resize(t.lods.size());
    g.lastUsed.assign(t.lods.size(), 0);
    if (!t.lods.empty()) {
      g.lods.back() = uploadMesh(t.lods.back().vertices, t.lods.back().indices, {3, 3, 2});
      gpu_->terrainBytes += meshBytes(t.lods.back());
    }
    gpu_->tiles.push_back(std::move(g));
  }
  glBindVertexArray(0);

  // Ground textures share one array: resized to the first one's size.
  gpu_->textureCount = int(scene.textures.size());
  if (!scene.textures.empty()) {
    const int tw = scene.textures[0].image.width, th = scene.textures[0].image.height;
    std::vector<io::Image8> resized;
    std::vector<const std::uint8_t*> layers;
    for (const auto& t : scene.textures) {
      if (t.image.width != tw || t.image.height != th || t.image.channels != 3) {
        io::Image8 r{tw, th, 3, std::vector<std::uint8_t>(std::size_t(tw) * th * 3)};
        for (int y = 0; y < th; ++y)
          for (int x = 0; x < tw; ++x) {
            const std::uint8_t* s = t.image.at(x * t.image.width / tw, y * t.image.height / th);
            for (int c = 0; c < 3; ++c)
              r.at(x, y)[c] = s[std::min(c, t.image.channels - 1)];
          }
        resized.push_back(std::move(r));
        layers.push_back(resized.back().pixels.data());
      } else {
        layers.push_back(t.image.pixels.data());
      }
    }
    gpu_->ground = textureArray(tw, th, layers, 3, true);
    for (const std::uint8_t* px : layers) { // linear means (every 7th texel is plenty)
      glm::dvec3 sum(0.0);
      std::size_t n = 0;
      for (std::size_t i = 0; i < std::size_t(tw) * th; i += 7, ++n)
        sum += glm::dvec3(geo::srgb8ToLinear(px[i * 3]), geo::srgb8ToLinear(px[i * 3 + 1]),
                          geo::srgb8ToLinear(px[i * 3 + 2]));
      gpu_->textureMeans.push_back(glm::vec3(sum / double(std::max<std::size_t>(n, 1))));
    }
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_REPEAT);
    std::vector<const std::uint8_t*> maps;
    for (const auto& m : scene.splatMaps)
      maps.push_back(m.pixels.data());
    gpu_->splat = textureArray(scene.splatMaps[0].width, scene.splatMaps[0].height, maps, 4, false);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    const auto& cm = scene.colourMap;
    gpu_->colourMap = texture2d(cm.width, cm.height, 3, cm.pixels.data(), GL_SRGB8, GL_RGB,
                                GL_UNSIGNED_BYTE, true, GL_CLAMP_TO_EDGE);
  } else {
    // No textures: a neutral colour map from the heights.
    const std::uint8_t grey[3] = {150, 135, 110};
    gpu_->colourMap =
        texture2d(1, 1, 3, grey, GL_SRGB8, GL_RGB, GL_UNSIGNED_BYTE, false, GL_CLAMP_TO_EDGE);
  }
  const auto& sd = scene.shoreDistanceM;
  gpu_->shore = texture2d(sd.width(), sd.height(), 1, sd.values().data(), GL_R32F, GL_RED, GL_FLOAT,
                          false, GL_CLAMP_TO_EDGE);
  const geo::Grid<std::uint8_t> sky = scene.skyView.spec() == scene.elevationM.spec()
                                          ? scene.skyView
                                          : geo::skyView(scene.elevationM);
  gpu_->skySeen = texture2d(sky.width(), sky.height(), 1, sky.values().data(), GL_R8, GL_RED,
                            GL_UNSIGNED_BYTE, false, GL_CLAMP_TO_EDGE);

  // The sea: a square far beyond the scene, at sea level.
  const double cx = 0.5 * (scene.grid.xMinM + scene.grid.xMaxM()),
               cy = 0.5 * (scene.grid.yMinM() + scene.grid.yMaxM);
  const float r = float(std::max(scene.grid.widthM(), scene.grid.heightM()) + 80000.0);
  const float quad[8] = {float(cx) - r, float(cy) - r, float(cx) + r, float(cy) - r,
                         float(cx) + r, float(cy) + r, float(cx) - r, float(cy) + r};
  gpu_->seaVao = makeVertexArray();
  gpu_->seaVbo = makeBuffer();
  glBindVertexArray(gpu_->seaVao.id());
  glBindBuffer(GL_ARRAY_BUFFER, gpu_->seaVbo.id());
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 8, nullptr);
  for (const auto& l : scene.lakes) {
    if (l.xy.empty()) continue;
    Gpu::Lake g;
    g.vao = makeVertexArray();
    g.vbo = makeBuffer();
    glBindVertexArray(g.vao.id());
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(l.xy.size() * sizeof(float)), l.xy.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 8, nullptr);
    g.count = GLsizei(l.xy.size() / 2);
    g.levelM = float(l.levelM);
    gpu_->lakes.push_back(std::move(g));
  }
  gpu_->emptyVao = makeVertexArray();
  glBindVertexArray(0);

  if (!scene.species.empty()) {
    // The drawn terrain's heights from above (LOD 0), so cover stands on the mesh.
    const auto& gr = scene.grid;
    const double res = std::max({1.0, gr.widthM() / 4096.0, gr.heightM() / 4096.0});
    const int hw = int(std::ceil(gr.widthM() / res)), hh = int(std::ceil(gr.heightM() / res));
    gpu_->heightProg = makeProgram("heightfield", withCommon(shaders::kHeightfieldVert).c_str(),
                                   withCommon(shaders::kHeightfieldFrag).c_str());
    gpu_->heightTex = makeTexture();
    glBindTexture(GL_TEXTURE_2D, gpu_->heightTex.id());
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R32F, hw, hh);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gpu_->heightFbo = makeFramebuffer();
    GLint prev = 0, vp[4];
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &prev);
    glGetIntegerv(GL_VIEWPORT, vp);
    glBindFramebuffer(GL_FRAMEBUFFER, gpu_->heightFbo.id());
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D,
                           gpu_->heightTex.id(), 0);
    glViewport(0, 0, hw, hh);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glClearColor(float(scene.seaLevelM), 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(gpu_->heightProg.id());
    const glm::vec4 rect(float(gr.xMinM), float(gr.yMaxM), float(hw * res), float(hh * res));
    glUniform4fv(uniform(gpu_->heightProg.id(), "uRect"), 1, glm::value_ptr(rect));
    // Tile by tile: LOD 0 of the whole island is never on the GPU at once.
    for (std::size_t i = 0; i < scene.tiles.size(); ++i) {
      const auto& lods = scene.tiles[i].lods;
      if (lods.empty()) continue;
      std::optional<MeshGpu> temp;
      const MeshGpu* m = gpu_->tiles[i].lods[0] ? &*gpu_->tiles[i].lods[0] : nullptr;
      if (!m) m = &temp.emplace(uploadMesh(lods[0].vertices, lods[0].indices, {3, 3, 2}));
      glBindVertexArray(m->vao.id());
      glDrawElements(GL_TRIANGLES, m->count, GL_UNSIGNED_INT, nullptr);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(prev));
    glViewport(vp[0], vp[1], vp[2], vp[3]);
    gpu_->cover = std::make_unique<CoverRenderer>(scene, gpu_->heightTex.id(), rect, streaming);
  }
  if (!scene.buildings.empty())
    gpu_->buildings = std::make_unique<BuildingRenderer>(scene.buildings);
  if (!scene.footprints.empty())
    gpu_->footprints = std::make_unique<FootprintRenderer>(scene.footprints);
  if (!scene.roads.empty()) gpu_->roads = std::make_unique<RoadRenderer>(scene.roads);
  const float lit[2] = {1.0f, 1.0f};
  gpu_->shadowLit = shadowArray(1, lit);
}

double Renderer::gpuFrameMs(bool wait) {
  return gpu_->timer.lastMs(wait);
}

CoverSettings* Renderer::coverSettings() {
  return gpu_->cover ? &gpu_->cover->settings : nullptr;
}

Renderer::~Renderer() = default;

std::vector<int> Renderer::chooseLods(const CameraPose& cam, int width, int height) const {
  const double aspect = double(width) / height;
  const glm::dmat4 vp = projectionMatrix(cam, aspect, 0.5) * viewMatrix(scene_, cam);
  const auto planes = frustumPlanes(vp);
  const double pixelsPerRadian = height / (2.0 * std::tan(verticalFovRad(cam, aspect) * 0.5));
  std::vector<int> out;
  for (const TileData& t : scene_.tiles) {
    if (!boxVisible(planes, t.boxMin, t.boxMax)) {
      out.push_back(-1);
      continue;
    }
    glm::dvec3 q;
    for (int k = 0; k < 3; ++k)
      q[k] = std::clamp(cam.position[k], double(t.boxMin[k]), double(t.boxMax[k]));
    const double d = std::max(glm::length(q - cam.position), 1.0);
    int lod = 0;
    for (int k = int(t.lods.size()) - 1; k > 0; --k)
      if (t.lods[std::size_t(k)].errorBoundM / d * pixelsPerRadian <= pixelError) {
        lod = k;
        break;
      }
    out.push_back(lod);
  }
  return out;
}

FrameStats Renderer::draw(const CameraPose& cam, int width, int height, bool complete) {
  const auto t0 = std::chrono::steady_clock::now();
  // Cast shadows of the terrain for this sun: recomputed when it has moved
  // (a walk's clock), a quarter of a degree being below what a frame shows.
  // Before the frame's timer: a new sun is set-up work, not drawing.
  if (!(std::abs(lighting_.sunAzimuthDeg - gpu_->seenAzimuthDeg) < 0.25 &&
        std::abs(lighting_.sunElevationDeg - gpu_->seenElevationDeg) < 0.1)) {
    const geo::Grid<std::uint8_t> seen =
        geo::sunVisibility(scene_.elevationM, lighting_.sunAzimuthDeg, lighting_.sunElevationDeg);
    gpu_->sunSeen = texture2d(seen.width(), seen.height(), 1, seen.values().data(), GL_R8, GL_RED,
                              GL_UNSIGNED_BYTE, false, GL_CLAMP_TO_EDGE);
    gpu_->seenAzimuthDeg = lighting_.sunAzimuthDeg;
    gpu_->seenElevationDeg = lighting_.sunElevationDeg;
  }
  // The sky and the aerial perspective for this sun and camera height:
  // re-baked (~10 ms) when either has moved by what a frame could show.
  if (!gpu_->air || gpu_->air->visibilityM() != lighting_.visibilityM) {
    gpu_->air = std::make_unique<geo::Atmosphere>(lighting_.visibilityM);
    gpu_->airAltitudeM = NAN;
  }
  // The camera's height on a fixed ladder (5 m steps up to 250 m, then 2 %
  // steps), so that every renderer of one view bakes the same tables.
  const double h = std::max(1.0, cam.position.z);
  const double cameraAltitudeM =
      h < 250 ? std::max(1.0, 5 * std::round(h / 5))
              : 250 * std::pow(1.02, std::round(std::log(h / 250) / std::log(1.02)));
  if (!(std::abs(lighting_.sunAzimuthDeg - gpu_->airAzimuthDeg) < 0.25 &&
        std::abs(lighting_.sunElevationDeg - gpu_->airElevationDeg) < 0.1 &&
        cameraAltitudeM == gpu_->airAltitudeM)) {
    gpu_->airGrid = geo::bakeSkyTables(*gpu_->air, cameraAltitudeM, lighting_.sunAzimuthDeg,
                                       lighting_.sunElevationDeg);
    const geo::SkyTables& t = gpu_->airGrid;
    gpu_->skyView = texture2d(t.skyU, t.skyV, 3, t.sky.data(), GL_RGB16F, GL_RGB, GL_FLOAT, false,
                              GL_CLAMP_TO_EDGE);
    gpu_->airIn = texture3d(t.airU, t.airV, t.airW, t.inscatter.data());
    gpu_->airT = texture3d(t.airU, t.airV, t.airW, t.transmittance.data());
    gpu_->airAzimuthDeg = lighting_.sunAzimuthDeg;
    gpu_->airElevationDeg = lighting_.sunElevationDeg;
    gpu_->airAltitudeM = cameraAltitudeM;
  }
  gpu_->timer.begin();
  FrameStats st;
  st.tilesTotal = int(scene_.tiles.size());
  const double aspect = double(width) / height;
  const glm::dmat4 view = viewMatrix(scene_, cam);
  const glm::dmat4 vp = projectionMatrix(cam, aspect, 0.5) * view;
  const glm::mat4 vpf(vp);
  const glm::mat4 invVp(glm::inverse(vp));
  const double sa = glm::radians(lighting_.sunAzimuthDeg),
               se = glm::radians(lighting_.sunElevationDeg);
  const glm::vec3 sun(float(std::sin(sa) * std::cos(se)), float(std::cos(sa) * std::cos(se)),
                      float(std::sin(se)));
  // The de-lit albedo's light too (src/texturing/light_model.hpp).
  const texturing::SunAndSky light = texturing::lightAt(lighting_.sunElevationDeg);
  const glm::vec3 sunColour(light.sun[0], light.sun[1], light.sun[2]),
      skyAmbient(light.sky[0], light.sky[1], light.sky[2]);
  // The air's radiance is per unit of the sun's irradiance above it; the
  // renderer's unit is the light model's (a white level surface under the sun
  // overhead shows kSunColour from the sun).
  const float exposure = float(texturing::exposureAt(lighting_.sunElevationDeg));
  const auto overhead = geo::sunTransmittance(90.0);
  const glm::vec3 sunScale(float(M_PI * texturing::kSunColour[0] / overhead[0]),
                           float(M_PI * texturing::kSunColour[1] / overhead[1]),
                           float(M_PI * texturing::kSunColour[2] / overhead[2]));
  const glm::vec3 camf(cam.position);
  const bool plantCasters = lighting_.plantShadows && gpu_->cover;
  const bool buildingCasters = lighting_.buildingShadows && (gpu_->buildings || gpu_->footprints);
  const bool shadows = (plantCasters || buildingCasters) && lighting_.sunElevationDeg > 1.0;
  const std::array<ShadowCascade, 2> cascades =
      shadowCascades(scene_, cam, aspect, glm::dvec3(sun), kShadowMapSize);
  const glm::mat4 shadowVp[2] = {glm::mat4(cascades[0].viewProj), glm::mat4(cascades[1].viewProj)};
  GLint target = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);

  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_FRAMEBUFFER_SRGB);
  glViewport(0, 0, width, height);
  glClearDepth(kSkyDepth);
  glClearColor(0, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  // Units 10..14 for every program (the cover's own textures use 5..7).
  bindTexture(10, GL_TEXTURE_2D, gpu_->sunSeen);
  bindTexture(11, GL_TEXTURE_2D, gpu_->skySeen);
  bindTexture(12, GL_TEXTURE_2D, gpu_->skyView);
  bindTexture(13, GL_TEXTURE_3D, gpu_->airIn);
  bindTexture(14, GL_TEXTURE_3D, gpu_->airT);
  const geo::SkyTables& air = gpu_->airGrid;
  const glm::vec2 skyGrid(air.skyU, air.skyV);
  const glm::vec3 airGrid(air.airU, air.airV, air.airW);
  const geo::GridSpec& dg = scene_.elevationM.spec();
  const glm::vec4 gridMap(float(dg.xMinM), float(dg.yMaxM), float(1.0 / dg.widthM()),
                          float(1.0 / dg.heightM()));
  auto common = [&](GLuint p) {
    glUseProgram(p);
    glUniform3fv(uniform(p, "uSunDir"), 1, glm::value_ptr(sun));
    glUniform3fv(uniform(p, "uSunColour"), 1, glm::value_ptr(sunColour));
    glUniform3fv(uniform(p, "uCamera"), 1, glm::value_ptr(camf));
    glUniform1i(uniform(p, "uSkyView"), 12);
    glUniform1i(uniform(p, "uAirIn"), 13);
    glUniform1i(uniform(p, "uAirT"), 14);
    glUniform2fv(uniform(p, "uSkyGrid"), 1, glm::value_ptr(skyGrid));
    glUniform3fv(uniform(p, "uAirGrid"), 1, glm::value_ptr(airGrid));
    glUniform1f(uniform(p, "uAirMaxDist"), float(air.maxDistanceM));
    glUniform1f(uniform(p, "uAirOn"), lighting_.aerialPerspective ? 1.0f : 0.0f);
    glUniform3fv(uniform(p, "uSunScale"), 1, glm::value_ptr(sunScale));
    glUniform1f(uniform(p, "uExposure"), exposure);
    glUniform1i(uniform(p, "uSunSeen"), 10);
    glUniform1i(uniform(p, "uSkySeen"), 11);
    glUniform4fv(uniform(p, "uGridMap"), 1, glm::value_ptr(gridMap));
    glUniform3fv(uniform(p, "uSkyAmbient"), 1, glm::value_ptr(skyAmbient));
    glUniform1i(uniform(p, "uShadow"), 15);
    glUniform1f(uniform(p, "uShadowOn"), shadows ? 1.0f : 0.0f);
    glUniformMatrix4fv(uniform(p, "uShadowVP"), 2, GL_FALSE, glm::value_ptr(shadowVp[0]));
    glUniform2f(uniform(p, "uShadowFar"), float(cascades[0].farM), float(cascades[1].farM));
    glUniform2f(uniform(p, "uShadowTexel"), float(cascades[0].texelM), float(cascades[1].texelM));
  };

  // The plants' shadows, from the sun, before anything reads them.
  if (shadows) {
    if (!gpu_->shadowDepth.id()) {
      gpu_->shadowDepth = shadowArray(kShadowMapSize, nullptr);
      gpu_->shadowFbo = makeFramebuffer();
      glBindFramebuffer(GL_FRAMEBUFFER, gpu_->shadowFbo.id());
      glDrawBuffer(GL_NONE);
      glReadBuffer(GL_NONE);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, gpu_->shadowFbo.id());
    for (std::size_t ci = 0; ci < cascades.size(); ++ci) {
      glFramebufferTextureLayer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, gpu_->shadowDepth.id(), 0,
                                GLint(ci));
      glClearDepth(1.0);
      glClear(GL_DEPTH_BUFFER_BIT);
    }
    if (plantCasters)
      st.shadowCasters =
          gpu_->cover->drawShadows(cam.position, cascades, gpu_->shadowFbo.id(),
                                   gpu_->shadowDepth.id(), kShadowMapSize, common, complete);
    if (buildingCasters && gpu_->buildings)
      st.buildingShadowCasters = gpu_->buildings->drawShadows(
          cascades, gpu_->shadowFbo.id(), gpu_->shadowDepth.id(), kShadowMapSize, common);
    if (buildingCasters && gpu_->footprints)
      st.buildingShadowCasters += gpu_->footprints->drawShadows(
          cascades, gpu_->shadowFbo.id(), gpu_->shadowDepth.id(), kShadowMapSize, common);
    glBindFramebuffer(GL_FRAMEBUFFER, GLuint(target));
    glViewport(0, 0, width, height);
  }
  bindTexture(15, GL_TEXTURE_2D_ARRAY, shadows ? gpu_->shadowDepth : gpu_->shadowLit);

  // Nearest first, so the depth test spares what they hide from shading: the
  // cover and the town, then the terrain, the sea, and the sky where nothing is.
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER); // reversed depth
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);

  // Terrain cover.
  if (gpu_->cover) {
    const CoverStats cs = gpu_->cover->draw(cam.position, vp, common, complete);
    st.grassRegions = cs.grassRegions;
    st.billboards = cs.billboards;
    st.instancesPerLod = cs.instancesPerLod;
    st.residentRegions = cs.residentRegions;
    st.pendingRegions = cs.pendingRegions;
    st.residentBytes = cs.residentBytes;
    st.grassGpuBytes = cs.grassGpuBytes;
  }

  // The town.
  glDisable(GL_CULL_FACE);
  if (gpu_->buildings) {
    const BuildingStats bs = gpu_->buildings->draw(cam.position, vp, common, gpu_->colourMap.id());
    st.buildingsNear = bs.near;
    st.buildingsFar = bs.far;
  }
  if (gpu_->footprints) {
    const FootprintStats fs =
        gpu_->footprints->draw(cam.position, vp, common, gpu_->colourMap.id());
    st.buildingsNear += fs.near;
    st.buildingsFar += fs.far;
  }
  if (gpu_->roads) st.roads = gpu_->roads->draw(cam.position, vp, common);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_TRUE);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  // Terrain.
  const GLuint tp = gpu_->terrain.id();
  common(tp);
  glUniformMatrix4fv(uniform(tp, "uViewProj"), 1, GL_FALSE, glm::value_ptr(vpf));
  glUniform1i(uniform(tp, "uTextureCount"), gpu_->textureCount);
  float tiles[kMaxTextures] = {};
  for (std::size_t k = 0; k < scene_.textures.size() && k < std::size_t(kMaxTextures); ++k)
    tiles[k] = float(scene_.textures[k].tileM);
  glUniform1fv(uniform(tp, "uTileM"), kMaxTextures, tiles);
  glm::vec3 means[kMaxTextures] = {};
  for (std::size_t k = 0; k < gpu_->textureMeans.size() && k < std::size_t(kMaxTextures); ++k)
    means[k] = gpu_->textureMeans[k];
  glUniform3fv(uniform(tp, "uMean"), kMaxTextures, glm::value_ptr(means[0]));
  glUniform1f(uniform(tp, "uDetailTint"), float(scene_.detailTint));
  glUniform1f(uniform(tp, "uDetailNear"), 250.0f);
  glUniform1f(uniform(tp, "uDetailFar"), 1600.0f);
  glUniform1f(uniform(tp, "uSeaLevel"), float(scene_.seaLevelM));
  glUniform3fv(uniform(tp, "uSkyAmbient"), 1, glm::value_ptr(skyAmbient));
  bindTexture(0, GL_TEXTURE_2D_ARRAY, gpu_->splat);
  bindTexture(1, GL_TEXTURE_2D_ARRAY, gpu_->ground);
  bindTexture(2, GL_TEXTURE_2D, gpu_->colourMap);
  bindTexture(3, GL_TEXTURE_2D, gpu_->shore);
  glUniform1i(uniform(tp, "uSplat"), 0);
  glUniform1i(uniform(tp, "uGround"), 1);
  glUniform1i(uniform(tp, "uColourMap"), 2);
  glUniform1i(uniform(tp, "uShore"), 3);
  const std::vector<int> lods = chooseLods(cam, width, height);
  st.tilesPerLod.assign(scene_.tiles.empty() ? 0 : scene_.tiles[0].lods.size(), 0);
  const std::uint64_t frame = ++gpu_->frame;
  int uploads = 0;
  for (std::size_t t = 0; t < lods.size(); ++t) {
    if (lods[t] < 0) continue;
    TileGpu& g = gpu_->tiles[t];
    int lod = lods[t];
    if (!g.lods[std::size_t(lod)]) {
      if (!streaming_ || complete || uploads < kStreamingUploadsPerFrame) {
        const TileLodData& l = scene_.tiles[t].lods[std::size_t(lod)];
        g.lods[std::size_t(lod)] = uploadMesh(l.vertices, l.indices, {3, 3, 2});
        gpu_->terrainBytes += meshBytes(l);
        ++uploads;
      } else {
        while (!g.lods[std::size_t(lod)]) // the finest one there is, for now
          ++lod;
      }
    }
    g.lastUsed[std::size_t(lod)] = frame;
    const MeshGpu& m = *g.lods[std::size_t(lod)];
    glBindVertexArray(m.vao.id());
    glDrawElements(GL_TRIANGLES, m.count, GL_UNSIGNED_INT, nullptr);
    st.triangles += std::size_t(m.count / 3);
    ++st.tilesDrawn;
    ++st.tilesPerLod[std::size_t(lod)];
  }
  // Finer LODs not drawn for a while leave the GPU (the coarsest stays).
  for (std::size_t t = 0; t < gpu_->tiles.size(); ++t) {
    TileGpu& g = gpu_->tiles[t];
    for (std::size_t k = 0; k + 1 < g.lods.size(); ++k)
      if (g.lods[k] && frame - g.lastUsed[k] > kTileLodIdleFrames) {
        g.lods[k].reset();
        gpu_->terrainBytes -= meshBytes(scene_.tiles[t].lods[k]);
      }
  }
  st.terrainGpuBytes = gpu_->terrainBytes;

  // The sea, over the terrain below sea level.
  glDisable(GL_CULL_FACE);
  const GLuint sp = gpu_->sea.id();
  common(sp);
  glUniformMatrix4fv(uniform(sp, "uViewProj"), 1, GL_FALSE, glm::value_ptr(vpf));
  glUniform1f(uniform(sp, "uSeaLevel"), float(scene_.seaLevelM));
  const auto& g = scene_.grid;
  glUniform4f(uniform(sp, "uGridRect"), float(g.xMinM), float(g.yMaxM), float(g.widthM()),
              float(g.heightM()));
  glUniform1i(uniform(sp, "uShore"), 3);
  glUniform1i(uniform(sp, "uLake"), 0);
  glUniform1i(uniform(sp, "uMarkWater"), markWater ? 1 : 0);
  glBindVertexArray(gpu_->seaVao.id());
  glDrawArrays(GL_TRIANGLE_FAN, 0, 4);
  // The lakes: the same water, still, each at its level over its own cells.
  glUniform1i(uniform(sp, "uLake"), 1);
  for (const Gpu::Lake& l : gpu_->lakes) {
    glUniform1f(uniform(sp, "uSeaLevel"), l.levelM);
    glBindVertexArray(l.vao.id());
    glDrawArrays(GL_TRIANGLES, 0, l.count);
  }

  // The sky where nothing was drawn (its depth is the far plane's, 0).
  glDepthFunc(GL_GEQUAL);
  glDepthMask(GL_FALSE);
  common(gpu_->sky.id());
  glUniformMatrix4fv(uniform(gpu_->sky.id(), "uInvViewProj"), 1, GL_FALSE, glm::value_ptr(invVp));
  glBindVertexArray(gpu_->emptyVao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_TRUE);
  glBindVertexArray(0);
  gpu_->timer.end();
  st.frameMs = gpu_->timer.lastMs(); // an earlier frame's: drawing never waits for the GPU
  st.cpuMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

RenderedImage renderOffscreen(const SceneBundle& scene, const CameraPose& camera, int width,
                              int height, std::optional<Lighting> lighting) {
  OffscreenContext ctx;
  Renderer renderer(scene, lighting);
  RenderTarget target(width, height, 4);
  target.bind();
  RenderedImage img;
  img.stats = renderer.draw(camera, width, height);
  img.width = width;
  img.height = height;
  img.rgb = target.readRgb();
  img.stats.frameMs = renderer.gpuFrameMs(true); // this frame's, now that it is read
  return img;
}

RenderedImage renderWater(const SceneBundle& scene, const CameraPose& camera, int width, int height,
                          double pixelError) {
  OffscreenContext ctx;
  Renderer renderer(scene);
  renderer.markWater = true;
  renderer.pixelError = pixelError;
  RenderTarget target(width, height, 4);
  target.bind();
  RenderedImage img;
  img.stats = renderer.draw(camera, width, height);
  img.width = width;
  img.height = height;
  const std::string rgba = target.readPixels();
  img.rgb.resize(std::size_t(width) * std::size_t(height) * 3);
  img.water.resize(std::size_t(width) * std::size_t(height));
  for (std::size_t i = 0; i < img.water.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k)
      img.rgb[3 * i + k] = std::uint8_t(rgba[4 * i + k]);
    img.water[i] = 1.0f - float(std::uint8_t(rgba[4 * i + 3])) / 255.0f;
  }
  return img;
}

} // namespace macchia::render
