#include "weights/curve.hpp"

#include <algorithm>

namespace macchia::weights {

double Curve::operator()(double t) const {
  switch (kind) {
  case Kind::Box:
    return 1.0;
  case Kind::Trapezoid: {
    double w = 1.0;
    if (rampLow > 0) w = std::min(w, t / rampLow);
    if (rampHigh > 0) w = std::min(w, (1.0 - t) / rampHigh);
    return std::clamp(w, 0.0, 1.0);
  }
  case Kind::Bump: {
    const double u = t * (1.0 - t);
    return 16.0 * u * u;
  }
  case Kind::Points: {
    if (points.empty()) return 1.0;
    if (t <= points.front().first) return points.front().second;
    if (t >= points.back().first) return points.back().second;
    const auto it = std::upper_bound(points.begin(), points.end(), t,
                                     [](double v, const auto& p) { return v < p.first; });
    const auto& [t1, w1] = *it;
    const auto& [t0, w0] = *(it - 1);
    return w0 + (w1 - w0) * (t - t0) / (t1 - t0);
  }
  }
  return 1.0;
}

double Curve::maxValue() const {
  if (kind != Kind::Points || points.empty()) return 1.0;
  double most = 0;
  for (const auto& [t, w] : points)
    most = std::max(most, w); // piecewise linear: the most is at a point
  return most;
}

} // namespace macchia::weights
