#include "weights/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace macchia::weights {

namespace {
// fBm is roughly Gaussian around 0 with most mass inside +-0.6: spread it over 0..1.
double spreadValue(const ParamRef& p, double x, double y) {
  return std::clamp(0.5 + geo::fbm(p.spreadSeed, x, y, p.spread) / 1.2, 0.0, 1.0);
}

double nearest(const geo::Grid<float>& g, double x, double y) {
  const auto& s = g.spec();
  const int c = std::clamp(int(std::floor(s.colOf(x) + 0.5)), 0, s.width - 1);
  const int r = std::clamp(int(std::floor(s.rowOf(y) + 0.5)), 0, s.height - 1);
  return g(c, r);
}
} // namespace

const geo::Grid<float>& Parameters::gridOf(const ParamRef& p) const {
  const geo::Grid<float>* g = nullptr;
  switch (p.kind) {
  case ParamRef::Kind::Elevation:
    g = in_.elevationM;
    break;
  case ParamRef::Kind::Slope:
    g = in_.slopeDeg;
    break;
  case ParamRef::Kind::Aspect:
    g = in_.aspectDeg;
    break;
  case ParamRef::Kind::ShoreDistance:
    g = in_.shoreDistanceM;
    break;
  case ParamRef::Kind::Custom:
    if (in_.custom) {
      auto it = in_.custom->find(p.custom);
      if (it != in_.custom->end()) g = &it->second;
    }
    break;
  default:
    break;
  }
  if (!g) throw std::logic_error("weights: no raster for parameter " + p.key());
  return *g;
}

double Parameters::classFactor(const ParamRef& p, double x, double y) const {
  if (!in_.classWeights) return 1.0; // no image: cover from slope and height alone
  double m = 0.0;
  for (int k : p.classes)
    m += geo::sampleBilinear((*in_.classWeights)[std::size_t(k)], x, y);
  m = std::min(m, 1.0);
  // Coastline reconstruction: below h_c (and where the image has no data) the
  // class factor counts as 1.
  const double influence =
      (in_.classInfluence ? geo::sampleBilinear(*in_.classInfluence, x, y) : 1.0) *
      (in_.imageCoverage ? geo::sampleBilinear(*in_.imageCoverage, x, y) : 1.0);
  return 1.0 - influence * (1.0 - m);
}

double Parameters::value(const ParamRef& p, double x, double y) const {
  switch (p.kind) {
  case ParamRef::Kind::Class:
    return classFactor(p, x, y);
  case ParamRef::Kind::Spread:
    return spreadValue(p, x, y);
  case ParamRef::Kind::Aspect:
    return nearest(gridOf(p), x, y); // angles do not interpolate
  default:
    return geo::sampleBilinear(gridOf(p), x, y);
  }
}

geo::Grid<float> Parameters::raster(const ParamRef& p, const geo::GridSpec& grid) const {
  geo::Grid<float> out(grid);
  tbb::parallel_for(0, grid.height, [&](int r) {
    float* row = out.row(r);
    const double y = grid.centreY(r);
    for (int c = 0; c < grid.width; ++c)
      row[c] = float(value(p, grid.centreX(c), y));
  });
  return out;
}

} // namespace macchia::weights
