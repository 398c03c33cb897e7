#pragma once
// classes_accuracy.png: the confusion matrices (classes and cover types) with
// recall and precision, so a user sees at a glance which classes to trust.
#include "classify/accuracy.hpp"
#include "geo/grid.hpp"

namespace macchia::classify {

geo::Grid<geo::Rgb8> accuracyChart(const Accuracy& a, const ClassSet& classes);

} // namespace macchia::classify
