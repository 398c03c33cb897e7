#include "weights/weighting.hpp"

#include <algorithm>
#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia::weights {

double weightAt(const WeightSpec& spec, const Parameters& params, double x, double y) {
  double w = 1.0;
  for (const Factor& f : spec.factors) {
    w *= f(params.value(f.param, x, y));
    if (w == 0.0) break;
  }
  return w;
}

GridWeighting::GridWeighting(const std::vector<WeightSpec>& specs, const Parameters& params,
                             const geo::GridSpec& grid)
    : specs_(specs)
    , grid_(grid) {
  for (const WeightSpec& s : specs_)
    for (const Factor& f : s.factors) {
      const std::string k = f.param.key();
      if (!rasters_.count(k)) rasters_.emplace(k, params.raster(f.param, grid));
    }
  for (const WeightSpec& s : specs_) {
    std::vector<const geo::Grid<float>*> fr;
    for (const Factor& f : s.factors)
      fr.push_back(&rasters_.at(f.param.key()));
    factorRasters_.push_back(std::move(fr));
  }
}

namespace {
// acc[i] *= (lo <= v <= hi) ? curve((v - lo) / (hi - lo)) : 0, NaN counting as 1;
// one loop per curve shape so each vectorises.
template <class Shape>
void rangeLoop(const float* v, float* acc, int n, float lo, float hi, Shape shape) {
  const float inv = 1.0f / (hi - lo);
  // Branch-free so the compiler vectorises it: masks as 0/1 floats.
  for (int i = 0; i < n; ++i) {
    const float x = v[i];
    const float w = shape((x - lo) * inv);
    const bool inside = (x >= lo) & (x <= hi); // false for NaN
    const bool unknown = x != x;
    const float f = inside ? w : 0.0f; // selects, not branches: w may be NaN
    acc[i] *= unknown ? 1.0f : f;
  }
}
} // namespace

void applyFactor(const Factor& f, const float* v, float* acc, int n) {
  const Curve& c = f.curve;
  if (f.param.direct()) {
    for (int i = 0; i < n; ++i)
      acc[i] *= (v[i] != v[i]) ? 1.0f : v[i];
    return;
  }
  const bool wraps = f.param.circular() && f.min > f.max;
  const float lo = float(f.min), hi = float(f.max);
  if (!wraps && c.kind == Curve::Kind::Box)
    return rangeLoop(v, acc, n, lo, hi, [](float) { return 1.0f; });
  if (!wraps && c.kind == Curve::Kind::Bump)
    return rangeLoop(v, acc, n, lo, hi, [](float t) {
      const float u = t * (1.0f - t);
      return 16.0f * u * u;
    });
  if (!wraps && c.kind == Curve::Kind::Trapezoid) {
    // A zero ramp is a vertical edge: that side of the trapezoid is 1.
    const float rl = c.rampLow > 0 ? float(1.0 / c.rampLow) : 0.0f;
    const float rh = c.rampHigh > 0 ? float(1.0 / c.rampHigh) : 0.0f;
    const float ol = c.rampLow > 0 ? 0.0f : 1.0f, oh = c.rampHigh > 0 ? 0.0f : 1.0f;
    return rangeLoop(v, acc, n, lo, hi, [=](float t) {
      const float a = t * rl + ol, b = (1.0f - t) * rh + oh;
      const float m = a < b ? a : b;
      return m < 1.0f ? (m > 0.0f ? m : 0.0f) : 1.0f;
    });
  }
  for (int i = 0; i < n; ++i)
    acc[i] *= float(f(v[i])); // points, wrapped aspect
}

namespace {
// One object's weights on row r from its factors' rasters.
void weightRow(const WeightSpec& spec, const std::vector<const geo::Grid<float>*>& in, int r,
               float* acc, int w) {
  std::fill(acc, acc + w, 1.0f);
  for (std::size_t k = 0; k < spec.factors.size(); ++k)
    applyFactor(spec.factors[k], in[k]->row(r), acc, w);
}
} // namespace

void GridWeighting::row(int r, const std::vector<float*>& out) const {
  for (std::size_t o = 0; o < specs_.size(); ++o)
    weightRow(specs_[o], factorRasters_[o], r, out[o], grid_.width);
}

std::vector<geo::Grid<float>> GridWeighting::grids() const {
  std::vector<geo::Grid<float>> out(specs_.size(), geo::Grid<float>(grid_));
  tbb::parallel_for(0, grid_.height, [&](int r) {
    std::vector<float*> rows;
    for (auto& g : out)
      rows.push_back(g.row(r));
    row(r, rows);
  });
  return out;
}

void streamObjectGrids(const std::vector<WeightSpec>& specs, const Parameters& params,
                       const geo::GridSpec& grid,
                       const std::function<void(std::size_t, geo::Grid<float>&&)>& take) {
  std::map<std::string, std::size_t> lastUser;
  for (std::size_t k = 0; k < specs.size(); ++k)
    for (const Factor& f : specs[k].factors)
      lastUser[f.param.key()] = k;
  std::map<std::string, geo::Grid<float>> rasters;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const WeightSpec& spec = specs[k];
    std::vector<const geo::Grid<float>*> in;
    for (const Factor& f : spec.factors) {
      auto it = rasters.find(f.param.key());
      if (it == rasters.end())
        it = rasters.emplace(f.param.key(), params.raster(f.param, grid)).first;
      in.push_back(&it->second);
    }
    geo::Grid<float> out(grid);
    tbb::parallel_for(0, grid.height,
                      [&](int r) { weightRow(spec, in, r, out.row(r), grid.width); });
    for (const Factor& f : spec.factors)
      if (lastUser.at(f.param.key()) == k) rasters.erase(f.param.key());
    take(k, std::move(out));
  }
}

} // namespace macchia::weights
