#pragma once
#include "geo/grid.hpp"
#include "weights/factor.hpp"

#include <map>
#include <string>
#include <vector>

namespace macchia::weights {

// The rasters parameters are read from (non-owning; the stage results own them).
struct ParameterInputs {
  const geo::Grid<float>* elevationM = nullptr; // DEM grid
  const geo::Grid<float>* slopeDeg = nullptr;
  const geo::Grid<float>* aspectDeg = nullptr;
  const geo::Grid<float>* shoreDistanceM = nullptr;
  const geo::Grid<float>* classInfluence = nullptr;            // coastline reconstruction, DEM grid
  const std::vector<geo::Grid<float>>* classWeights = nullptr; // image grid; null: no image
  const geo::Grid<float>* imageCoverage = nullptr;             // image grid
  const std::map<std::string, geo::Grid<float>>* custom = nullptr;
};

// Parameter values anywhere in the frame, one value at a time (scattering)
// or as a raster on any grid (texturing).
class Parameters {
public:
  explicit Parameters(const ParameterInputs& inputs)
      : in_(inputs) {}

  double value(const ParamRef& p, double xM, double yM) const;
  geo::Grid<float> raster(const ParamRef& p, const geo::GridSpec& grid) const;
  const ParameterInputs& inputs() const { return in_; }

private:
  double classFactor(const ParamRef& p, double xM, double yM) const;
  const geo::Grid<float>& gridOf(const ParamRef& p) const;
  ParameterInputs in_;
};

} // namespace macchia::weights
