#pragma once
#include "bundle/bundle.hpp"
#include "render/cover_selection.hpp"
#include "render/shadow_cascades.hpp"

#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace macchia::render {

using bundle::SceneBundle;

struct CoverStats {
  int grassRegions = 0;                        // regions drawn
  std::size_t billboards = 0;                  // grass billboards drawn
  std::vector<std::size_t> instancesPerLod;    // high cover, per LOD (the last is the billboard)
  int residentRegions = 0, pendingRegions = 0; // cover regions in memory / being read
  std::size_t residentBytes = 0;               // their cover in memory
  std::size_t grassGpuBytes = 0;               // grass instance buffers on the GPU
};

// Grass billboards and high-cover models (a current GL context is needed).
// The terrain's height texture places them on the drawn mesh.
class CoverRenderer {
public:
  // `streaming`: regions are read on a background thread and drawn once read
  // (the viewer); otherwise each draw waits for every region it needs.
  CoverRenderer(const SceneBundle& scene, unsigned heightTexture, const glm::vec4& heightRect,
                bool streaming = false);
  ~CoverRenderer();
  // Shared uniforms (sun, haze, camera) are set by the caller on each program via `common`.
  // `complete`: wait for every region within reach even when streaming.
  CoverStats draw(const glm::dvec3& camera, const glm::dmat4& viewProj,
                  const std::function<void(unsigned)>& common, bool complete = false);
  // The plants' meshes into each cascade's layer of the framebuffer's depth
  // texture array (`fbo`, `depthArray`; the caller clears it), seen from the sun: every
  // resident plant near a cascade's sphere, at the LOD its distance draws
  // (the billboard's at the finest mesh level). Returns the instances drawn.
  std::size_t drawShadows(const glm::dvec3& camera, const std::array<ShadowCascade, 2>& cascades,
                          unsigned fbo, unsigned depthArray, int mapSize,
                          const std::function<void(unsigned)>& common, bool complete = false);
  CoverSettings settings;

private:
  struct Gpu;
  const SceneBundle& scene_;
  bool streaming_ = false;
  std::unique_ptr<Gpu> gpu_;
};

} // namespace macchia::render
