#pragma once
// A species' weight raster in 16 bits: on a whole island the scatter holds one
// per species on the splat grid, and floats would double what they cost.
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::scatter {

struct WeightGrid {
  geo::Grid<std::uint16_t> steps; // weight / scale, rounded
  double scale = 0;               // the largest weight / 65535 (weights are >= 0)

  // Negative and non-finite weights count as 0.
  static WeightGrid from(const geo::Grid<float>& w);
  const geo::GridSpec& spec() const { return steps.spec(); }
  double operator()(int col, int row) const { return steps(col, row) * scale; }
  double sample(double xM, double yM) const { return geo::sampleBilinear(steps, xM, yM) * scale; }
};

} // namespace macchia::scatter
