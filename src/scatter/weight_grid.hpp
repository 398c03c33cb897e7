#pragma once
// A species' weight raster in 16 bits: on a whole island the scatter holds one
// per species on the splat grid, and floats would double what they cost.
#include "geo/grid.hpp"

#include <cstdint>

namespace macchia::scatter {

struct WeightGrid {
  geo::Grid<std::uint16_t> steps; // weight / scale, rounded
  double scale = 0;               // the bound / 65535 (weights are >= 0)

  // Negative and non-finite weights count as 0, weights over `bound` as
  // `bound`. The bound is the scene's (weights::upperBound), never the
  // raster's own largest value, so a window of the island quantises as the
  // island does; bound <= 0: the raster's largest value.
  static WeightGrid from(const geo::Grid<float>& w, double bound = 0);
  const geo::GridSpec& spec() const { return steps.spec(); }
  double operator()(int col, int row) const { return steps(col, row) * scale; }
  double sample(double xM, double yM) const { return geo::sampleBilinear(steps, xM, yM) * scale; }
};

} // namespace macchia::scatter
