#pragma once
// The town's buildings (buildings.bin), instanced: a box per building, a hip
// roof over the tiled ones. Two levels of detail by distance: near, windows
// and roof tiles in the shader and the roofs' own mesh; far, plain walls under
// a flat top in the roof's colour.
#include "render/shadow_cascades.hpp"
#include "town/buildings.hpp"

#include <array>
#include <functional>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

namespace macchia::render {

struct BuildingStats {
  std::size_t near = 0, far = 0; // buildings drawn at each level of detail
};

class BuildingRenderer {
public:
  explicit BuildingRenderer(const std::vector<town::Building>& buildings);
  ~BuildingRenderer();
  // Shared uniforms are set by the caller on the program via `common`.
  // `colourMap`: the terrain's colour map (the image's colours over the DEM
  // grid): flat roofs lean to it, so the town from above keeps the image's tones.
  BuildingStats draw(const glm::dvec3& camera, const glm::dmat4& viewProj,
                     const std::function<void(unsigned)>& common, unsigned colourMap);
  // The buildings near each cascade's sphere into its layer of `depthArray`
  // (attached to `fbo`), over what is there (the caller clears). Returns the
  // buildings drawn.
  std::size_t drawShadows(const std::array<ShadowCascade, 2>& cascades, unsigned fbo,
                          unsigned depthArray, int mapSize,
                          const std::function<void(unsigned)>& common);
  static constexpr double kNearM = 700; // windows and roof meshes within this distance

private:
  struct Gpu;
  std::unique_ptr<Gpu> gpu_;
  std::vector<town::Building> buildings_;
};

} // namespace macchia::render
