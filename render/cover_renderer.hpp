#pragma once
#include "bundle/bundle.hpp"
#include "render/cover_selection.hpp"

#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace macchia::render {

using bundle::SceneBundle;

struct CoverStats {
  int grassRegions = 0;                     // regions drawn
  std::size_t billboards = 0;               // grass billboards drawn
  std::vector<std::size_t> instancesPerLod; // high cover, per LOD (the last is the billboard)
};

// Grass billboards and high-cover models (a current GL context is needed).
// The terrain's height texture places them on the drawn mesh.
class CoverRenderer {
public:
  CoverRenderer(const SceneBundle& scene, unsigned heightTexture, const glm::vec4& heightRect);
  ~CoverRenderer();
  // Shared uniforms (sun, haze, camera) are set by the caller on each program via `common`.
  CoverStats draw(const glm::dvec3& camera, const glm::dmat4& viewProj,
                  const std::function<void(unsigned)>& common);
  CoverSettings settings;
  // The selection the last draw used (for tests): per plant, its LOD choice.
  std::vector<LodChoice> lastChoices;

private:
  struct Gpu;
  const SceneBundle& scene_;
  std::unique_ptr<Gpu> gpu_;
};

} // namespace macchia::render
