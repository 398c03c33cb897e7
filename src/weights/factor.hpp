#pragma once
// Eq. (1) of the paper: an object's weight is the product of one factor per
// input parameter it declares; each factor is 0 outside the parameter's range.
#include "geo/noise.hpp"
#include "weights/curve.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace macchia::weights {

// What a factor reads. A new parameter kind is a new Kind and a producer in
// parameters.cpp; the weighting code never changes.
struct ParamRef {
  enum class Kind {
    Elevation,     // metres above sea level
    Slope,         // degrees
    Aspect,        // degrees clockwise from north; ranges may wrap (e.g. [300, 60])
    ShoreDistance, // metres to the shoreline, negative at sea
    Class,         // membership of the listed classes (0..1): the value is the factor
    Custom,        // a scene raster (moisture, wind, ...)
    Spread         // per-object fBm noise in 0..1, so an object forms patches
  };
  Kind kind = Kind::Elevation;
  std::string custom;           // Custom: the raster's name
  std::vector<int> classes;     // Class: class indices whose memberships add up
  geo::FbmParams spread;        // Spread: the noise
  std::uint64_t spreadSeed = 0; // Spread: the object's own stream

  // The scene file's `param` value ("slope", "class", ...).
  const char* name() const;
  // A canonical text naming the parameter (rasters are shared by key).
  std::string key() const;
  // The value itself is the factor (class membership): no range, no curve.
  bool direct() const { return kind == Kind::Class; }
  bool circular() const { return kind == Kind::Aspect; }
};

struct Factor {
  ParamRef param;
  double min = 0.0, max = 1.0; // circular parameters: min > max wraps through 360
  Curve curve;

  // The factor for a parameter value (NaN, e.g. aspect on flat ground, gives 1).
  double operator()(double value) const;
};

struct WeightSpec {
  std::string name;
  std::vector<Factor> factors;
};

// The most Eq. (1) can give for `spec` anywhere, from the scene alone: the
// product of its factors' most (at least 1, which an unknown value gives; a
// class membership is at most 1). The weight
// rasters are quantised against it, so every tile of an island quantises
// alike (docs/tiling.md).
double upperBound(const WeightSpec& spec);

} // namespace macchia::weights
