#include "stages/classification.hpp"

#include "classify/classifier.hpp"
#include "classify/cleanup.hpp"

namespace macchia {

Classification classifyRgb(const ClassifySettings& settings, const geo::Grid<geo::Rgb8>& rgb,
                           const geo::Grid<std::uint8_t>& valid,
                           const geo::Grid<std::uint8_t>* landMask) {
  Classification out;
  out.classes = settings.classes;
  out.haze = classify::estimateHaze(rgb, landMask ? landMask : &valid, settings.haze);
  out.corrected = classify::applyHaze(rgb, out.haze);
  const classify::Classifier classifier(settings.classes);
  out.classMap = classifier.classify(out.corrected, &valid, nullptr);
  const int n = int(settings.classes.classes.size());
  out.speckleRemoved = classify::removeSpeckle(out.classMap, n, settings.minAreaPx);
  out.fractions = classify::classFractions(out.classMap, n);
  out.weights = classify::classWeights(out.classMap, n, settings.smoothingM);
  return out;
}

std::optional<Classification> classifyImage(const ClassifyOptions& options,
                                            const Georeferenced& geo) {
  if (!geo.image) return std::nullopt;
  const ImageLayer& img = *geo.image;
  // Land pixels: image data over DEM cells above the coastal height.
  geo::Grid<std::uint8_t> land(img.rgb.spec(), 0);
  std::size_t landCount = 0;
  for (int r = 0; r < land.height(); ++r)
    for (int c = 0; c < land.width(); ++c) {
      if (!img.valid(c, r)) continue;
      const double z =
          geo::sampleBilinear(geo.elevationM, land.spec().centreX(c), land.spec().centreY(r));
      if (z > options.landAboveM) land(c, r) = 1, ++landCount;
    }
  // Too little land to find a dark object on: use the whole image.
  const bool useLand = landCount >= 1000;
  return classifyRgb(options, img.rgb, img.valid, useLand ? &land : nullptr);
}

} // namespace macchia
