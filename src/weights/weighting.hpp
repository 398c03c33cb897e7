#pragma once
#include "geo/grid.hpp"
#include "weights/factor.hpp"
#include "weights/parameters.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace macchia::weights {

// Eq. (1) at one point.
double weightAt(const WeightSpec& spec, const Parameters& params, double xM, double yM);

// Eq. (1) for several objects on one grid. The parameter rasters are computed
// once (shared by every object that reads the same parameter); rows are then
// products of factors over contiguous floats.
class GridWeighting {
public:
  GridWeighting(const std::vector<WeightSpec>& specs, const Parameters& params,
                const geo::GridSpec& grid);
  const geo::GridSpec& grid() const { return grid_; }
  std::size_t objectCount() const { return specs_.size(); }
  // Weights of every object on row r: out[object][col].
  void row(int r, const std::vector<float*>& out) const;
  // Whole grids, one per object (for tests and small scenes).
  std::vector<geo::Grid<float>> grids() const;

private:
  std::vector<WeightSpec> specs_;
  geo::GridSpec grid_;
  std::map<std::string, geo::Grid<float>> rasters_;
  std::vector<std::vector<const geo::Grid<float>*>> factorRasters_; // per object, per factor
};

// Eq. (1) for each object in turn, for scenes too large to hold every
// parameter raster at once: a parameter's raster is computed when the first
// object reads it and freed after the last one has; `take(k, grid)` gets
// object k's weights, in order.
void streamObjectGrids(const std::vector<WeightSpec>& specs, const Parameters& params,
                       const geo::GridSpec& grid,
                       const std::function<void(std::size_t, geo::Grid<float>&&)>& take);

// Multiplies acc[i] by factor(values[i]) for n values.
void applyFactor(const Factor& f, const float* values, float* acc, int n);

} // namespace macchia::weights
