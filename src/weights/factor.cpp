#include "weights/factor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia::weights {

const char* ParamRef::name() const {
  switch (kind) {
  case Kind::Elevation:
    return "elevation";
  case Kind::Slope:
    return "slope";
  case Kind::Aspect:
    return "aspect";
  case Kind::ShoreDistance:
    return "shore_distance";
  case Kind::Class:
    return "class";
  case Kind::Custom:
    return "custom";
  case Kind::Spread:
    return "spread";
  }
  return "?";
}

std::string ParamRef::key() const {
  char buf[200];
  switch (kind) {
  case Kind::Elevation:
  case Kind::Slope:
  case Kind::Aspect:
  case Kind::ShoreDistance:
    return name();
  case Kind::Custom:
    return "custom:" + custom;
  case Kind::Class: {
    std::string k = "class:";
    for (int c : classes)
      k += std::to_string(c) + ",";
    return k;
  }
  case Kind::Spread:
    std::snprintf(buf, sizeof buf, "spread:%llu:%.9g:%d:%.9g:%.9g",
                  static_cast<unsigned long long>(spreadSeed), spread.scaleM, spread.octaves,
                  spread.persistence, spread.lacunarity);
    return buf;
  }
  return "?";
}

double Factor::operator()(double v) const {
  if (std::isnan(v)) return 1.0;
  if (param.direct()) return v;
  double t;
  if (param.circular() && min > max) {
    const double span = max + 360.0 - min;
    double d = std::fmod(v - min, 360.0);
    if (d < 0) d += 360.0;
    if (d > span) return 0.0;
    t = d / span;
  } else {
    if (v < min || v > max) return 0.0;
    t = (v - min) / (max - min);
  }
  return curve(t);
}

double upperBound(const WeightSpec& spec) {
  double most = 1.0;
  // An unknown value (flat ground's aspect) gives 1 whatever the curve: a
  // factor's most is never under 1.
  for (const Factor& f : spec.factors)
    if (!f.param.direct()) most *= std::max(1.0, f.curve.maxValue());
  return most;
}

} // namespace macchia::weights
