#pragma once
#include <utility>
#include <vector>

namespace macchia::weights {

// A weight curve on [0, 1] (the paper's Fig. 2 is one of them). A factor
// scales its parameter's range [min, max] onto [0, 1] and reads the curve there.
struct Curve {
  enum class Kind {
    Box,       // 1 across the range
    Trapezoid, // rises over rampLow, 1 in the middle, falls over rampHigh
    Bump,      // smooth rise and fall, 1 at the middle: 16 t^2 (1 - t)^2
    Points     // piecewise linear through user points (t, w), t increasing
  };
  Kind kind = Kind::Box;
  double rampLow = 0.2, rampHigh = 0.2;          // trapezoid ramp widths, fractions of the range
  std::vector<std::pair<double, double>> points; // points: t in [0, 1] strictly increasing, w >= 0

  double operator()(double t) const; // t must be in [0, 1]
  double maxValue() const;           // the most it gives anywhere on [0, 1]
};

} // namespace macchia::weights
