#pragma once
// The trained land-cover method: an OpenCV random forest (cv::ml::RTrees) on
// per-pixel features, trained on labelled pixels, with spatially
// cross-validated accuracy so a user knows how far to trust the map.
#include "classify/accuracy.hpp"
#include "classify/features.hpp"
#include "geo/grid.hpp"

#include <cstdint>
#include <vector>

namespace macchia::classify {

// [classify.forest]
struct ForestSettings {
  int trees = 100;        // 1..1000
  int maxDepth = 20;      // 1..40
  int minSamples = 2;     // 1..1000: a node with fewer is not split
  int windowPx = 5;       // texture window, odd 3..15
  int folds = 5;          // spatial cross-validation folds, 2..20
  double blockM = 1000.0; // side of the spatial blocks folds are made of, 30..100000 m
};

// One labelled pixel: its index in the image grid, class and spatial block.
struct TrainingSample {
  std::size_t pixel = 0;
  int cls = 0;
  std::int64_t block = 0;
};

// Trains on all samples and classifies every valid pixel; kNoClass elsewhere.
geo::Grid<std::uint8_t> classifyWithForest(const Features& features,
                                           const geo::Grid<std::uint8_t>& valid,
                                           const std::vector<TrainingSample>& samples,
                                           int classCount, const ForestSettings& settings,
                                           std::uint64_t seed);

// Spatial k-fold cross-validation: whole blocks go to one fold (seeded), each
// fold is predicted by a forest trained on the others.
Accuracy crossValidate(const Features& features, const std::vector<TrainingSample>& samples,
                       int classCount, const ForestSettings& settings, std::uint64_t seed);

// The block of a point: blocks of blockM metres on the local grid.
std::int64_t spatialBlock(double xM, double yM, double blockM);

} // namespace macchia::classify
