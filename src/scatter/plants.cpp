#include "scatter/plants.hpp"

#include <cmath>

namespace macchia::scatter {

RegionGrid RegionGrid::over(const geo::GridSpec& g, double regionM) {
  RegionGrid r;
  r.xMinM = g.xMinM;
  r.yMaxM = g.yMaxM;
  r.regionM = regionM;
  r.cols = std::max(1, int(std::ceil(g.widthM() / regionM - 1e-9)));
  r.rows = std::max(1, int(std::ceil(g.heightM() / regionM - 1e-9)));
  return r;
}

int RegionGrid::indexOf(double x, double y) const {
  const int c = std::clamp(int(std::floor((x - xMinM) / regionM)), 0, cols - 1);
  const int r = std::clamp(int(std::floor((yMaxM - y) / regionM)), 0, rows - 1);
  return r * cols + c;
}

std::size_t GrassField::total() const {
  std::size_t n = 0;
  for (const auto& r : perRegion)
    n += r.size();
  return n;
}

std::array<double, 2> GrassField::position(int region, const GrassInstance& g) const {
  const int col = region % regions.cols, row = region / regions.cols;
  const double step = regions.regionM / GrassInstance::kSteps;
  return {regions.x0(col) + (g.u() + 0.5) * step, regions.y1(row) - (g.v() + 0.5) * step};
}

} // namespace macchia::scatter
