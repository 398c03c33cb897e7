#include "stages/texturing.hpp"

#include "geo/colour_space.hpp"
#include "geo/error.hpp"
#include "geo/solar.hpp"
#include "texturing/albedo.hpp"
#include "weights/weighting.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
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

geo::GridSpec texelsOver(const geo::GridSpec& t, const geo::GridSpec& dem) {
  // A hair of tolerance: a tile's corner is the island's moved by whole DEM
  // cells, which are whole texels where the DEM cell is (a third by default).
  const double eps = 1e-6;
  const int c0 = std::clamp(int(std::floor((dem.xMinM - t.xMinM) / t.cellM + eps)), 0, t.width);
  const int c1 = std::clamp(int(std::ceil((dem.xMaxM() - t.xMinM) / t.cellM - eps)), c0, t.width);
  const int r0 = std::clamp(int(std::floor((t.yMaxM - dem.yMaxM) / t.cellM + eps)), 0, t.height);
  const int r1 = std::clamp(int(std::ceil((t.yMaxM - dem.yMinM()) / t.cellM - eps)), r0, t.height);
  return {std::max(1, c1 - c0), std::max(1, r1 - r0), t.xMinM + c0 * t.cellM,
          t.yMaxM - r0 * t.cellM, t.cellM};
}

namespace {
// The colours the colour map leans to: the image's own when it is surface
// reflectance (the air already out of it); else the haze-corrected ones. A
// land-cover map's classes without an image have none.
const geo::Grid<geo::Rgb8>* imageColours(const TextureOptions& options, const Georeferenced& geo,
                                         const std::optional<Classification>& classes) {
  if (!(classes && geo.image && !classes->corrected.empty())) return nullptr;
  if (options.imageSurfaceReflectance && geo.image->rgb.spec() == geo.elevationM.spec())
    return &geo.image->rgb;
  return &classes->corrected;
}
} // namespace

std::optional<Texturing::DeLit> deLitImage(const TextureOptions& options, const Georeferenced& geo,
                                           const std::optional<Classification>& classes,
                                           const classify::Coast& coast, const SkyView& sky) {
  const geo::GridSpec& dem = geo.elevationM.spec();
  const geo::Grid<geo::Rgb8>* colours = imageColours(options, geo, classes);
  if (!(colours && options.delight && options.imageAcquiredS && colours->spec() == dem &&
        coast.sea.spec() == dem))
    return std::nullopt;
  const geo::LonLat c =
      geo.frame.toLonLat(0.5 * (dem.xMinM + dem.xMaxM()), 0.5 * (dem.yMinM() + dem.yMaxM));
  const geo::SunPosition sun =
      geo::sunPosition({std::int64_t(*options.imageAcquiredS)}, c.lat, c.lon);
  geo::Grid<std::uint8_t> valid(dem, 0), land(dem, 0);
  for (int r = 0; r < dem.height; ++r)
    for (int cc = 0; cc < dem.width; ++cc) {
      valid(cc, r) = classes->classMap(cc, r) != classify::kNoClass;
      land(cc, r) = coast.sea(cc, r) == 0;
    }
  texturing::DeLitAlbedo d =
      texturing::deLight(*colours, valid, geo.elevationM, sky.open, land, sun.azimuthDeg,
                         sun.elevationDeg, &classes->classMap);
  return Texturing::DeLit{sun.azimuthDeg,
                          sun.elevationDeg,
                          d.imageHillshadeR,
                          d.albedoHillshadeR,
                          d.albedoHillshadeRWithinClass,
                          std::move(d.albedo)};
}

std::optional<Texturing> textureTerrain(const TextureOptions& options, const Georeferenced& geo,
                                        const std::optional<Classification>& classes,
                                        const classify::Coast& coast, const SkyView& sky,
                                        const std::optional<Texturing::DeLit>* delit,
                                        const geo::GridSpec* splatOn) {
  const auto& defs = options.textures;
  if (defs.empty()) return std::nullopt;
  const geo::GridSpec grid = splatOn ? *splatOn : splatGrid(options.cellM, geo.elevationM.spec());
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
  // light, where the image has data and shows land on land.
  const geo::Grid<geo::Rgb8>* colours = imageColours(options, geo, classes);
  out.delit = delit ? *delit : deLitImage(options, geo, classes, coast, sky);
  if (out.delit && !(out.delit->albedo.spec() == geo.elevationM.spec()))
    throw std::logic_error("textureTerrain: the de-lit image is not on the DEM grid");
  if (colours && options.imageBlend > 0) {
    const auto lin = geo::srgb8ToLinear;
    const auto srgb = geo::linearToSrgb8;
    const auto& img = out.delit ? out.delit->albedo : *colours;
    geo::Grid<geo::Rgb8>& cm = out.splat.colourMap;
    // The image's colour at every texel, in linear light: bicubic, so that the
    // image's detail (30 m Landsat pixels on 10 m texels) stays as sharp as it is.
    const auto& is = img.spec();
    cv::Mat src(is.height, is.width, CV_32FC3), up;
    for (int r = 0; r < is.height; ++r)
      for (int c = 0; c < is.width; ++c) {
        const geo::Rgb8 v = img(c, r);
        src.at<cv::Vec3f>(r, c) = cv::Vec3f(float(lin(v.r)), float(lin(v.g)), float(lin(v.b)));
      }
    // Texel centres on the image grid (both grids share the DEM's extent).
    cv::Mat mapX(cm.height(), cm.width(), CV_32FC1), mapY(cm.height(), cm.width(), CV_32FC1);
    for (int r = 0; r < cm.height(); ++r)
      for (int c = 0; c < cm.width(); ++c) {
        mapX.at<float>(r, c) = float(is.colOf(cm.spec().centreX(c)));
        mapY.at<float>(r, c) = float(is.rowOf(cm.spec().centreY(r)));
      }
    cv::remap(src, up, mapX, mapY, cv::INTER_CUBIC, cv::BORDER_REPLICATE);
    // Where the image shows land and the coast is land: the image's colour is
    // the ground's, even in the coastal band below h_c (there the classes do
    // not drive the cover, but the colour is still the place's). Where it shows
    // water over land (a shore the DEM and the image place differently) the
    // textures' colour stays.
    geo::Grid<float> imageLand(is, 0.0f);
    const bool onDem = is == coast.sea.spec();
    for (int r = 0; r < is.height; ++r)
      for (int c = 0; c < is.width; ++c) {
        const std::uint8_t k = classes->classMap(c, r);
        const bool land = k != classify::kNoClass && k < classes->classes.classes.size() &&
                          classes->classes.classes[k].cover != classify::Cover::Water;
        imageLand(c, r) = land && (!onDem || coast.sea(c, r) == 0) ? 1.0f : 0.0f;
      }
    tbb::parallel_for(0, cm.height(), [&](int r) {
      for (int c = 0; c < cm.width(); ++c) {
        const double x = cm.spec().centreX(c), y = cm.spec().centreY(r);
        const double k = options.imageBlend * geo::sampleBilinear(classes->weights.coverage, x, y) *
                         geo::sampleBilinear(imageLand, x, y);
        if (k <= 0) continue;
        const cv::Vec3f v = up.at<cv::Vec3f>(r, c);
        geo::Rgb8& o = cm(c, r);
        o = {srgb(lin(o.r) * (1 - k) + std::clamp(double(v[0]), 0.0, 1.0) * k),
             srgb(lin(o.g) * (1 - k) + std::clamp(double(v[1]), 0.0, 1.0) * k),
             srgb(lin(o.b) * (1 - k) + std::clamp(double(v[2]), 0.0, 1.0) * k)};
      }
    });
  }
  return out;
}

} // namespace macchia
