#include "stages/texturing.hpp"

#include "geo/colour_space.hpp"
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

geo::GridSpec splatGrid(std::optional<double> cellM, const geo::GridSpec& dem) {
  const double cell = cellM.value_or(dem.cellM / 3.0);
  geo::GridSpec g = dem;
  g.cellM = cell;
  g.width = std::max(1, int(std::ceil(dem.widthM() / cell - 1e-6)));
  g.height = std::max(1, int(std::ceil(dem.heightM() / cell - 1e-6)));
  return g;
}

std::optional<Texturing> textureTerrain(const TextureOptions& options, const Georeferenced& geo,
                                        const std::optional<Classification>& classes,
                                        const classify::Coast& coast) {
  const auto& defs = options.textures;
  if (defs.empty()) return std::nullopt;
  const geo::GridSpec grid = splatGrid(options.cellM, geo.elevationM.spec());
  if (grid.cells() > options.maxImagePixels)
    throw InputError(options.fileLabel + " texturing.cell_m: the splat maps would be " +
                     std::to_string(grid.width) + " x " + std::to_string(grid.height) +
                     " texels, over limits.max_image_pixels");
  Texturing out;
  out.textures.resize(defs.size());
  tbb::parallel_for(std::size_t(0), defs.size(), [&](std::size_t i) {
    const TextureDef& d = defs[i];
    out.textures[i] =
        d.procedural
            ? texturing::makeProcedural(d.kind, d.name, options.textureSize,
                                        objectSeed(options.seed, "texture:" + d.name, 0x544558))
            : texturing::loadTexture(d.path.string(), d.name);
    texturing::applyTint(out.textures[i], d.tint);
  });
  std::vector<weights::WeightSpec> specs;
  std::vector<std::array<double, 3>> means;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    specs.push_back(defs[i].weights);
    means.push_back(out.textures[i].meanSrgb);
  }
  const weights::Parameters params(parameterInputs(geo, classes, coast));
  const weights::GridWeighting weighting(specs, params, grid);
  out.splat = texturing::computeSplat(weighting, means, options.fallback);
  // Beyond the paper: the colour map (distant terrain) can lean towards the real
  // image's colour, so the place reads as itself from the air. Mixed in linear
  // light, where the image has data and above the coastal band.
  if (classes && options.imageBlend > 0) {
    const auto lin = geo::srgb8ToLinear;
    const auto srgb = geo::linearToSrgb8;
    const auto& img = classes->corrected;
    geo::Grid<geo::Rgb8>& cm = out.splat.colourMap;
    for (int r = 0; r < cm.height(); ++r)
      for (int c = 0; c < cm.width(); ++c) {
        const double x = cm.spec().centreX(c), y = cm.spec().centreY(r);
        const double k = options.imageBlend * geo::sampleBilinear(classes->weights.coverage, x, y) *
                         geo::sampleBilinear(coast.classInfluence, x, y);
        if (k <= 0) continue;
        // The image colour at this texel (bilinear over the image grid).
        const auto& s = img.spec();
        const double fc = std::clamp(s.colOf(x), 0.0, s.width - 1.0),
                     fr = std::clamp(s.rowOf(y), 0.0, s.height - 1.0);
        const int c0 = std::min(int(fc), s.width - 2), r0 = std::min(int(fr), s.height - 2);
        const double tx = fc - c0, ty = fr - r0;
        auto ch = [&](int k3) {
          auto at = [&](int cc, int rr) {
            const geo::Rgb8 v = img(cc, rr);
            return lin(k3 == 0 ? v.r : k3 == 1 ? v.g : v.b);
          };
          return (at(c0, r0) * (1 - tx) + at(c0 + 1, r0) * tx) * (1 - ty) +
                 (at(c0, r0 + 1) * (1 - tx) + at(c0 + 1, r0 + 1) * tx) * ty;
        };
        geo::Rgb8& o = cm(c, r);
        o = {srgb(lin(o.r) * (1 - k) + ch(0) * k), srgb(lin(o.g) * (1 - k) + ch(1) * k),
             srgb(lin(o.b) * (1 - k) + ch(2) * k)};
      }
  }
  return out;
}

} // namespace macchia
