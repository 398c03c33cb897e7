#include "stages/texturing.hpp"

#include "geo/error.hpp"
#include "weights/weighting.hpp"

#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia {

weights::ParameterInputs parameterInputs(const Georeferenced& geo,
                                         const std::optional<Classification>& classes,
                                         const classify::Coast& coast) {
  weights::ParameterInputs in;
  in.elevationM = &geo.elevationM;
  in.slopeDeg = &geo.terrain.slopeDeg;
  in.aspectDeg = &geo.terrain.aspectDeg;
  in.shoreDistanceM = &coast.distanceToShoreM;
  in.classInfluence = &coast.classInfluence;
  if (classes) {
    in.classWeights = &classes->weights.perClass;
    in.imageCoverage = &classes->weights.coverage;
  }
  in.custom = &geo.custom;
  return in;
}

geo::GridSpec splatGrid(const Scene& scene, const geo::GridSpec& dem) {
  const double cell = scene.texturing.cellM.value_or(dem.cellM / 3.0);
  geo::GridSpec g = dem;
  g.cellM = cell;
  g.width = std::max(1, int(std::ceil(dem.widthM() / cell - 1e-6)));
  g.height = std::max(1, int(std::ceil(dem.heightM() / cell - 1e-6)));
  return g;
}

std::optional<Texturing> textureTerrain(const Scene& scene, const Georeferenced& geo,
                                        const std::optional<Classification>& classes,
                                        const classify::Coast& coast) {
  const auto& defs = scene.texturing.textures;
  if (defs.empty()) return std::nullopt;
  const geo::GridSpec grid = splatGrid(scene, geo.elevationM.spec());
  if (grid.cells() > scene.limits.maxImagePixels)
    throw InputError(scene.file.filename().string() +
                     " texturing.cell_m: the splat maps would be " + std::to_string(grid.width) +
                     " x " + std::to_string(grid.height) + " texels, over limits.max_image_pixels");
  Texturing out;
  out.textures.resize(defs.size());
  tbb::parallel_for(std::size_t(0), defs.size(), [&](std::size_t i) {
    const TextureDef& d = defs[i];
    out.textures[i] =
        d.procedural
            ? texturing::makeProcedural(d.kind, d.name, scene.texturing.textureSize,
                                        objectSeed(scene.seed, "texture:" + d.name, 0x544558))
            : texturing::loadTexture(d.path.string(), d.name);
  });
  std::vector<weights::WeightSpec> specs;
  std::vector<std::array<double, 3>> means;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    specs.push_back(defs[i].weights);
    means.push_back(out.textures[i].meanSrgb);
  }
  const weights::Parameters params(parameterInputs(geo, classes, coast));
  const weights::GridWeighting weighting(specs, params, grid);
  out.splat = texturing::computeSplat(weighting, means, scene.texturing.fallback);
  return out;
}

} // namespace macchia
