#pragma once
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "render/cover_selection.hpp"

#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <vector>

namespace macchia::render {

// The renderer draws a bundle: its types come from the bundle layer.
using bundle::CameraPose;
using bundle::SceneBundle;

struct Lighting {
  double sunAzimuthDeg = 235; // a Mediterranean summer afternoon
  double sunElevationDeg = 47;
  double visibilityM = 40000; // the air's aerosol (geo::Atmosphere): 2 % contrast left here
  // The air between the camera and what it sees. Off: the ground as a
  // surface-reflectance product shows it (the sky is still drawn).
  bool aerialPerspective = true;
  // The plants' and the buildings' cast shadows on the terrain, the grass,
  // the town and each other (render/shadow_cascades.hpp). Both off: only the
  // terrain's own shadows.
  bool plantShadows = true;
  bool buildingShadows = true;
};

// The scene's own light: the sun of its moment (report.json light) when it
// names one, else the fixed default above.
Lighting sceneLighting(const SceneBundle& scene);
// The sun of moment `t` over the scene's centre.
Lighting lightingAt(const SceneBundle& scene, const geo::UtcTime& t);

struct FrameStats {
  double frameMs = 0;        // GPU time of the newest finished frame (GL timer queries)
  double cpuMs = 0;          // time spent issuing this frame's commands
  std::size_t triangles = 0; // terrain triangles drawn
  int tilesDrawn = 0, tilesTotal = 0;
  std::vector<int> tilesPerLod;             // tiles drawn at each LOD
  int grassRegions = 0;                     // grass regions drawn
  std::size_t billboards = 0;               // grass billboards drawn
  std::vector<std::size_t> instancesPerLod; // high cover: meshes LOD 0..2, then the billboard
  // Paging: cover regions in memory (and still being read), their bytes, and
  // the grass instance buffers on the GPU.
  int residentRegions = 0, pendingRegions = 0;
  std::size_t residentBytes = 0, grassGpuBytes = 0;
  std::size_t terrainGpuBytes = 0;       // tile LOD meshes on the GPU (the coarsest of every tile,
                                         // the finer ones while drawn)
  std::size_t shadowCasters = 0;         // plant instances drawn into the shadow cascades
  std::size_t buildingShadowCasters = 0; // buildings drawn into them (per cascade)
  std::size_t buildingsNear = 0, buildingsFar = 0; // buildings drawn with and without detail
  std::size_t roads = 0;                           // OSM's roads drawn (their chunks in view)
};

// Reversed depth (0 at the far plane, more precision far away): the depth
// buffer holds this where nothing was drawn, i.e. the sky.
inline constexpr float kSkyDepth = 0.0f;

// Draws a scene bundle with OpenGL (a current 4.1+ core context is required):
// sky, terrain with splat textures fading to the colour map, the sea. Terrain
// tiles take the coarsest LOD whose error projects to at most
// `pixelError` pixels, and are culled by the view frustum.
class Renderer {
public:
  // `streaming`: the cover is paged in on a background thread and drawn as it
  // arrives (the viewer); otherwise every frame is complete (offscreen).
  // No lighting: sceneLighting(scene).
  explicit Renderer(const SceneBundle& scene, std::optional<Lighting> lighting = std::nullopt,
                    bool streaming = false);
  ~Renderer();
  // Into the bound framebuffer of the given size.
  // `complete`: even when streaming, wait for every region and upload every
  // tile LOD this view needs (the viewer's screenshots: what `render` makes).
  FrameStats draw(const CameraPose& camera, int width, int height, bool complete = false);
  // The LOD each tile would take (-1: culled), for tests and stats.
  std::vector<int> chooseLods(const CameraPose& camera, int width, int height) const;
  double pixelError = 1.5; // 0: every tile at LOD 0
  // Water (the sea's and the lakes' passes) is drawn with alpha 0 and all else
  // with alpha 1: the frame's alpha is the water pass's own mask (tests).
  bool markWater = false;
  CoverSettings* coverSettings(); // null without cover
  // The GPU time of the last drawn frame; `wait` blocks until it is known.
  double gpuFrameMs(bool wait = false);
  const SceneBundle& scene() const { return scene_; }
  // Per frame (a walk whose clock moves the sun): read by the next draw.
  void setLighting(const Lighting& l) { lighting_ = l; }
  const Lighting& lighting() const { return lighting_; }

private:
  struct Gpu;
  const SceneBundle& scene_;
  Lighting lighting_;
  bool streaming_ = false;
  std::unique_ptr<Gpu> gpu_;
};

struct RenderedImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb; // top row first
  std::vector<float> water; // renderWater: the share of each pixel's samples the water pass drew
  FrameStats stats;
};

// One offscreen frame (EGL, no window): context, renderer, 4x MSAA target.
RenderedImage renderOffscreen(const SceneBundle& scene, const CameraPose& camera, int width,
                              int height, std::optional<Lighting> lighting = std::nullopt);
// The same with Renderer::markWater, `water` filled: where the frame shows the
// sea or a lake (tests), every tile at its LOD for `pixelError` (0: LOD 0).
RenderedImage renderWater(const SceneBundle& scene, const CameraPose& camera, int width, int height,
                          double pixelError = 1.5);

} // namespace macchia::render
