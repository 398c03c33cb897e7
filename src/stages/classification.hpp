#pragma once
// Stage 2: land cover from the image in HSV (PIPELINE.md §2).
#include "classify/accuracy.hpp"
#include "classify/class_weights.hpp"
#include "classify/haze.hpp"
#include "classify/hsv_classes.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace macchia {

struct Classification {
  classify::ClassSet classes;
  classify::HazeCorrection haze;
  geo::Grid<geo::Rgb8> corrected;   // the image after haze correction
  geo::Grid<std::uint8_t> classMap; // image grid; classify::kNoClass where no data
  classify::ClassWeights weights;   // smoothed per-class memberships + coverage
  std::vector<double> fractions;    // share of valid pixels per class
  std::size_t speckleRemoved = 0;
  // Against the scene's training labels: spatially cross-validated (trained)
  // or plain agreement (HSV); absent without labels.
  classify::Accuracy accuracy;
  std::vector<std::uint64_t> trainingPerClass; // labelled pixels per class
  // From [classify.terrain] (no image, no map): no evidence of where water is.
  bool fromTerrain = false;
  std::uint64_t landcoverInterior = 0; // training_from = "landcover": interior pixels there were
};

// What classification may use besides the image: where lon/lat falls on the
// image grid (for training labels), further bands and the terrain under it.
struct ClassifyContext {
  std::function<geo::LocalXY(const geo::LonLat&)> toGrid; // empty: not georeferenced
  const std::vector<std::pair<std::string, geo::Grid<float>>>* bands = nullptr;
  const geo::Grid<float>* heightM = nullptr;
  const geo::Grid<float>* slopeDeg = nullptr;
  double terrainFloorM = -1e9; // classify::FeatureInputs::terrainFloorM
  // The smoothed per-class weight maps (Classification::weights): the build's
  // texturing and scatter read them; `macchia classify` writes none, and on a
  // large image they were two thirds of its time.
  bool weights = true;
  // The haze-corrected image (Classification::corrected): the build's coast
  // fusion and haze preview read it, and the trained forest's features; for
  // HSV rules alone the correction is folded into the colour table instead.
  bool corrected = true;
  // [landcover]: the map's codes on the image's grid and its own spacing (the
  // class map of method "landcover", the labels of training_from "landcover").
  const geo::Grid<float>* landcover = nullptr;
  double landcoverCellM = 0.0;
  // [osm]: the land use's codes on the image's grid and each code's tag.
  const OsmLayer* osm = nullptr;
};

// Classifies the georeferenced image, or takes the land-cover map's classes
// (method "landcover", image or not), or with neither the terrain's
// ([classify.terrain]); nullopt when there is none of these. The dark
// object for haze correction is searched on land (DEM above options.landAboveM),
// where shadowed and densely vegetated ground are the darkest objects.
std::optional<Classification> classifyImage(const ClassifyOptions& options,
                                            const Georeferenced& geo);
// Whether classifyImage gives classes: an image, a land-cover map it takes,
// or [classify.terrain] rules for a scene with neither.
bool classifies(const ClassifyOptions& options, const Georeferenced& geo);

// The land-cover map's codes as the class map (method "landcover").
Classification classifyLandcover(const ClassifySettings& settings, const geo::Grid<float>& codes,
                                 const ClassifyContext& context = {});

// The same on any image (`macchia classify`): `landMask` may be null.
Classification classifyRgb(const ClassifySettings& settings, const geo::Grid<geo::Rgb8>& rgb,
                           const geo::Grid<std::uint8_t>& valid,
                           const geo::Grid<std::uint8_t>* landMask,
                           const ClassifyContext& context = {});

// What a user should check about a class map (stderr and report.json
// "warnings"): a water class on land well above sea_level_m, a haze correction
// that subtracted nothing or whose dark object is clipped pixels, a class over
// half of the image (water the DEM agrees with aside), a class with no pixel.
std::vector<std::string> classificationWarnings(const ClassifySettings& settings,
                                                const Classification& c, const Georeferenced& geo,
                                                double seaLevelM);

} // namespace macchia
