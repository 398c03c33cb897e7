#include "scatter/weight_grid.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace macchia::scatter {

namespace {
float clean(float v) {
  return std::isfinite(v) && v > 0 ? v : 0.0f;
}
} // namespace

WeightGrid WeightGrid::from(const geo::Grid<float>& w, double bound) {
  const auto values = w.values();
  const double most = bound > 0 ? bound
                                : tbb::parallel_reduce(
                                      tbb::blocked_range<std::size_t>(0, values.size()), 0.0f,
                                      [&](const tbb::blocked_range<std::size_t>& r, float m) {
                                        for (std::size_t i = r.begin(); i < r.end(); ++i)
                                          m = std::max(m, clean(values[i]));
                                        return m;
                                      },
                                      [](float a, float b) { return std::max(a, b); });
  WeightGrid out{geo::Grid<std::uint16_t>(w.spec(), 0), most / 65535.0};
  if (most <= 0) return out;
  const double toSteps = 65535.0 / most;
  auto steps = out.steps.values();
  tbb::parallel_for(std::size_t(0), values.size(), [&](std::size_t i) {
    steps[i] = std::uint16_t(std::min(65535.0, std::round(double(clean(values[i])) * toSteps)));
  });
  return out;
}

} // namespace macchia::scatter
