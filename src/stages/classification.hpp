#pragma once
// Stage 2: land cover from the image in HSV (PIPELINE.md §2).
#include "classify/class_weights.hpp"
#include "classify/haze.hpp"
#include "classify/hsv_classes.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"

#include <optional>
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
};

// Classifies the georeferenced image; nullopt when the scene has none. The dark
// object for haze correction is searched on land (DEM above options.landAboveM),
// where shadowed and densely vegetated ground are the darkest objects.
std::optional<Classification> classifyImage(const ClassifyOptions& options,
                                            const Georeferenced& geo);

// The same on any image (`macchia classify`): `landMask` may be null.
Classification classifyRgb(const ClassifySettings& settings, const geo::Grid<geo::Rgb8>& rgb,
                           const geo::Grid<std::uint8_t>& valid,
                           const geo::Grid<std::uint8_t>* landMask);

} // namespace macchia
