#include "stages/classification.hpp"

#include "classify/classifier.hpp"
#include "classify/cleanup.hpp"
#include "classify/features.hpp"
#include "classify/forest.hpp"
#include "classify/landcover.hpp"
#include "classify/training_samples.hpp"
#include "geo/error.hpp"
#include "geo/labelled_shapes.hpp"
#include "geo/terrain_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia {

namespace {

// A training file holds at most this many features (points or polygons).
constexpr std::size_t kMaxTrainingFeatures = 1'000'000;

classify::SampleSet readSamples(const ClassifySettings& settings,
                                const geo::Grid<std::uint8_t>& valid,
                                const ClassifyContext& context) {
  if (!context.toGrid)
    throw InputError("classify.training: " + settings.trainingAsWritten +
                     ": labels need a georeferenced image to fall on");
  const auto shapes =
      geo::readLabelledShapes(settings.training->string(), "class", kMaxTrainingFeatures);
  classify::SampleSet set =
      classify::trainingSamples(shapes, settings.classes, context.toGrid, valid,
                                settings.forest.blockM, settings.trainingAsWritten);
  if (set.samples.empty())
    throw InputError("classify.training: none of the " + std::to_string(shapes.size()) +
                     " labels in " + settings.trainingAsWritten +
                     " falls on the image's data (wrong CRS or another place?)");
  return set;
}

// Map pixels per class the forest trains on: enough for its trees, few
// enough that the largest cover does not drown the rest.
constexpr std::size_t kLandcoverSamplesPerClass = 4000;

// Training labels from a class map (a land-cover map's, OSM's tagged
// areas'): its pixels at least edgePx from another class, thinned per class.
classify::SampleSet mapLabels(const ClassifySettings& settings, const geo::Grid<std::uint8_t>& map,
                              const geo::Grid<std::uint8_t>& valid, int edgePx,
                              const std::string& from, std::uint64_t& interior) {
  const int n = int(settings.classes.classes.size());
  classify::LandcoverSamples s = classify::landcoverSamples(
      map, valid, n, edgePx, settings.forest.blockM, kLandcoverSamplesPerClass, settings.seed);
  if (s.samples.empty())
    throw InputError("classify.training_from = \"" + from + "\": no pixel of a mapped class " +
                     "at least " + std::to_string(edgePx) +
                     " image pixel(s) from its class edges lies on the image's data");
  interior = s.interior;
  return classify::SampleSet{std::move(s.samples), 0, std::move(s.perClass)};
}

// The extract's land use as classes, kNoClass where no mapped tag is.
geo::Grid<std::uint8_t> osmClassMap(const ClassifySettings& settings, const OsmLayer& osm) {
  std::vector<std::pair<double, int>> classOf;
  for (std::size_t k = 0; k < osm.tags.size(); ++k) {
    const auto& table = settings.osm->classOfTag;
    const auto it =
        std::lower_bound(table.begin(), table.end(), std::pair<std::string, int>{osm.tags[k], -1});
    if (it != table.end() && it->first == osm.tags[k])
      classOf.push_back({double(k + 1), it->second});
  }
  return classify::landcoverClassMap(osm.landuse, classOf);
}

// Tagged areas over a class map (grids alike): they win where they are.
void overlay(geo::Grid<std::uint8_t>& map, const geo::Grid<std::uint8_t>& top) {
  for (std::size_t i = 0; i < map.values().size(); ++i)
    if (top.values()[i] != classify::kNoClass) map.values()[i] = top.values()[i];
}

// The terrain's zonation ([classify.terrain]) on the DEM grid; none without rules.
std::optional<geo::Grid<std::uint8_t>> terrainClasses(const ClassifySettings& options,
                                                      const geo::Grid<float>& elevationM) {
  if (!options.terrain || options.classes.classes.empty()) return std::nullopt;
  const geo::TerrainParams t = geo::computeTerrainParams(elevationM);
  classify::TerrainClassRules rules = *options.terrain;
  rules.landAboveM = options.landAboveM;
  return classify::terrainClassMap(elevationM, t.slopeDeg, t.aspectDeg, rules);
}

} // namespace

Classification classifyLandcover(const ClassifySettings& settings, const geo::Grid<float>& codes,
                                 const ClassifyContext& context) {
  Classification out;
  out.classes = settings.classes;
  const int n = int(settings.classes.classes.size());
  out.classMap = classify::landcoverClassMap(codes, settings.landcover->classOf);
  out.speckleRemoved = classify::removeSpeckle(out.classMap, n, settings.minAreaPx);
  out.fractions = classify::classFractions(out.classMap, n);
  if (context.weights) out.weights = classify::classWeights(out.classMap, n, settings.smoothingM);
  return out;
}

Classification classifyRgb(const ClassifySettings& settings, const geo::Grid<geo::Rgb8>& rgb,
                           const geo::Grid<std::uint8_t>& valid,
                           const geo::Grid<std::uint8_t>* landMask,
                           const ClassifyContext& context) {
  Classification out;
  out.classes = settings.classes;
  out.haze = classify::estimateHaze(rgb, landMask ? landMask : &valid, settings.haze);
  const bool trained = settings.method == ClassifyMethod::Trained;
  if (context.corrected || trained) out.corrected = classify::applyHaze(rgb, out.haze);
  const int n = int(settings.classes.classes.size());
  std::optional<classify::SampleSet> labels;
  if (settings.training && settings.trainingFrom == TrainingFrom::Labels)
    labels = readSamples(settings, valid, context);
  if (trained && settings.trainingFrom == TrainingFrom::Landcover) {
    // One map cell from any other class: within it the map's edge could be anywhere.
    const int edgePx = std::max(1, int(std::lround(context.landcoverCellM / valid.spec().cellM)));
    labels = mapLabels(settings,
                       classify::landcoverClassMap(*context.landcover, settings.landcover->classOf),
                       valid, edgePx, "landcover", out.landcoverInterior);
  }
  if (trained && settings.trainingFrom == TrainingFrom::Osm) // one pixel: OSM's edges are exact
    labels = mapLabels(settings, osmClassMap(settings, *context.osm), valid, 1, "osm",
                       out.landcoverInterior);
  if (settings.method == ClassifyMethod::Landcover) {
    // The map is the class map; the image still gives the coast its colours.
    out.classMap = classify::landcoverClassMap(*context.landcover, settings.landcover->classOf);
    for (std::size_t i = 0; i < out.classMap.values().size(); ++i)
      if (!valid.values()[i]) out.classMap.values()[i] = classify::kNoClass;
  } else if (trained) {
    classify::FeatureInputs in;
    in.rgb = &out.corrected;
    if (context.bands)
      for (const auto& [name, band] : *context.bands)
        in.bands.emplace_back(name, &band);
    in.heightM = context.heightM;
    in.slopeDeg = context.slopeDeg;
    in.terrainFloorM = context.terrainFloorM;
    in.windowPx = settings.forest.windowPx;
    const classify::Features features = classify::computeFeatures(in);
    out.classMap = classify::classifyWithForest(features, valid, labels->samples, n,
                                                settings.forest, settings.seed);
    out.accuracy =
        classify::crossValidate(features, labels->samples, n, settings.forest, settings.seed);
  } else {
    const classify::Classifier classifier(settings.classes);
    out.classMap = out.corrected.empty() ? classifier.classify(rgb, &valid, &out.haze)
                                         : classifier.classify(out.corrected, &valid, nullptr);
  }
  out.speckleRemoved = classify::removeSpeckle(out.classMap, n, settings.minAreaPx);
  if (context.osm && settings.osm &&
      (settings.method == ClassifyMethod::Osm || settings.osm->overrideImage)) {
    // The extract's tagged areas over the image's classes ([osm] override, or
    // method "osm" with an image: the image's classes where OSM has none).
    const geo::Grid<std::uint8_t> top = osmClassMap(settings, *context.osm);
    geo::Grid<std::uint8_t> masked = top;
    for (std::size_t i = 0; i < masked.values().size(); ++i)
      if (!valid.values()[i]) masked.values()[i] = classify::kNoClass;
    overlay(out.classMap, masked);
  }
  if (labels) {
    if (settings.method != ClassifyMethod::Trained) {
      std::vector<classify::LabelledPixel> px;
      for (const auto& s : labels->samples)
        px.push_back({s.pixel, s.cls});
      const auto values = out.classMap.values();
      out.accuracy = classify::agreement({values.begin(), values.end()}, px, n);
    }
    out.accuracy.samplesOutside = std::int64_t(labels->outside);
    out.trainingPerClass.assign(labels->perClass.begin(), labels->perClass.end());
  }
  out.fractions = classify::classFractions(out.classMap, n);
  if (context.weights) out.weights = classify::classWeights(out.classMap, n, settings.smoothingM);
  return out;
}

std::optional<Classification> classifyImage(const ClassifyOptions& options,
                                            const Georeferenced& geo) {
  ClassifyContext context;
  if (geo.landcover) {
    context.landcover = &*geo.landcover;
    context.landcoverCellM = geo.landcoverCellM;
  }
  if (geo.osm) context.osm = &*geo.osm;
  if (!geo.image) {
    if (options.method == ClassifyMethod::Landcover && geo.landcover)
      return classifyLandcover(options, *geo.landcover, context);
    // Neither image nor map: the terrain's zonation (the DEM's holes are NaN
    // here, so no class), and the extract's land use over it.
    std::optional<geo::Grid<std::uint8_t>> base = terrainClasses(options, geo.elevationM);
    const bool osm = options.method == ClassifyMethod::Osm && geo.osm && options.osm;
    if (!base && !osm) return std::nullopt;
    Classification out;
    out.classes = options.classes;
    out.fromTerrain = !osm; // tagged water is water
    const int n = int(options.classes.classes.size());
    out.classMap = base ? std::move(*base)
                        : geo::Grid<std::uint8_t>(geo.elevationM.spec(), classify::kNoClass);
    out.speckleRemoved = classify::removeSpeckle(out.classMap, n, options.minAreaPx);
    if (osm) overlay(out.classMap, osmClassMap(options, *geo.osm));
    out.fractions = classify::classFractions(out.classMap, n);
    out.weights = classify::classWeights(out.classMap, n, options.smoothingM);
    return out;
  }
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
  context.toGrid = [&geo](const geo::LonLat& p) { return geo.frame.toLocal(p.lat, p.lon); };
  context.bands = &img.extra;
  context.heightM = &geo.elevationM;
  std::optional<geo::TerrainParams> terrain;
  if (options.method == ClassifyMethod::Trained) {
    // The DEM's holes are still NaN here: the forest reads them as missing.
    terrain = geo::computeTerrainParams(geo.elevationM);
    context.slopeDeg = &terrain->slopeDeg;
    context.terrainFloorM = options.landAboveM; // sea.coast_height_m
  }
  return classifyRgb(options, img.rgb, img.valid, useLand ? &land : nullptr, context);
}

bool classifies(const ClassifyOptions& options, const Georeferenced& geo) {
  if (geo.image) return true;
  if (options.method == ClassifyMethod::Landcover && geo.landcover) return true;
  if (options.method == ClassifyMethod::Osm && geo.osm && options.osm) return true;
  return options.terrain && !options.classes.classes.empty();
}

std::vector<std::string> classificationWarnings(const ClassifySettings& settings,
                                                const Classification& c, const Georeferenced& geo,
                                                double seaLevelM) {
  std::vector<std::string> out;
  if (!geo.image) return out;
  const ImageLayer& img = *geo.image;
  const auto& classes = c.classes.classes;
  const std::size_t n = classes.size();
  // Water above sea level: 10 m is well beyond SRTM's noise over flat land.
  constexpr double kHighM = 10.0;
  std::vector<std::size_t> count(n, 0), high(n, 0), low(n, 0);
  std::vector<double> highest(n, -1e300);
  const geo::GridSpec& spec = c.classMap.spec();
  for (int r = 0; r < spec.height; ++r)
    for (int col = 0; col < spec.width; ++col) {
      const std::uint8_t k = c.classMap(col, r);
      if (k >= n) continue;
      ++count[k];
      const double z = geo::sampleBilinear(geo.elevationM, spec.centreX(col), spec.centreY(r));
      if (!std::isfinite(z)) continue;
      if (z <= seaLevelM) ++low[k];
      if (z > seaLevelM + kHighM) ++high[k], highest[k] = std::max(highest[k], z);
    }
  const double cellKm2 = spec.cellM * spec.cellM / 1e6;
  char b[512];
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& name = classes[k].name;
    if (classes[k].cover == classify::Cover::Water && count[k] &&
        high[k] > std::max<std::size_t>(20, count[k] / 100)) {
      std::snprintf(b, sizeof b,
                    "classify: water class \"%s\" covers %.2f km² (%.1f %% of it) of land more "
                    "than %.0f m above sea_level_m (up to %.0f m): shadow or dark vegetation "
                    "read as water? The sea is decided by the DEM there, but the class's cover "
                    "elsewhere is suspect",
                    name.c_str(), double(high[k]) * cellKm2,
                    100.0 * double(high[k]) / double(count[k]), kHighM, highest[k]);
      out.emplace_back(b);
    }
    if (c.fractions[k] > 0.5 &&
        !(classes[k].cover == classify::Cover::Water && low[k] * 2 > count[k])) {
      std::snprintf(b, sizeof b,
                    "classify: class \"%s\" takes %.0f %% of the image: are the class rules "
                    "(or the training labels) too broad?",
                    name.c_str(), 100.0 * c.fractions[k]);
      out.emplace_back(b);
    }
    // A crops class with no colour rule cannot come from the image's colours
    // (it comes from maps): its absence from an HSV class map is no news.
    const bool mapOnly = classes[k].cover == classify::Cover::Crops && classes[k].boxes.empty() &&
                         settings.method == ClassifyMethod::Hsv;
    if (count[k] == 0 && !mapOnly) {
      std::snprintf(b, sizeof b, "classify: class \"%s\" takes no pixel of the image%s",
                    name.c_str(),
                    settings.method == ClassifyMethod::Trained && k < c.trainingPerClass.size() &&
                            c.trainingPerClass[k] < 10
                        ? " (it has fewer than 10 training pixels)"
                        : "");
      out.emplace_back(b);
    }
  }
  if (settings.haze.enabled) {
    if (c.haze.haze[0] == 0 && c.haze.haze[1] == 0 && c.haze.haze[2] == 0)
      out.emplace_back("classify.haze: the haze correction subtracted nothing (the dark object "
                       "is 0 in some band): the image is already corrected, or stretched so "
                       "dark objects clip; disable it or give image.value_range");
    // Clipped pixels: a channel at 0 in at least the dark-object percentile
    // of the image, so the dark object is the clipping, not the darkest ground.
    std::size_t clipped = 0;
    for (std::size_t i = 0; i < img.rgb.values().size(); ++i) {
      const geo::Rgb8 v = img.rgb.values()[i];
      if (img.valid.values()[i] && (v.r == 0 || v.g == 0 || v.b == 0)) ++clipped;
    }
    const double share = img.validPixels ? 100.0 * double(clipped) / double(img.validPixels) : 0;
    if (clipped > 0 && share >= settings.haze.darkPercentile) {
      std::snprintf(b, sizeof b,
                    "classify.haze: %.2f %% of the image's pixels have a band at 0 (clipped), "
                    "at least the dark-object percentile (%.2f %%): the haze estimate is driven "
                    "by clipped pixels, not by the darkest ground; give image.value_range so "
                    "dark objects keep their value",
                    share, settings.haze.darkPercentile);
      out.emplace_back(b);
    }
  }
  return out;
}

} // namespace macchia
