#include "scene/weights_reader.hpp"

#include "geo/error.hpp"
#include "scene/preset.hpp"

#include <cstdio>

namespace macchia::scene {

namespace {

using weights::Curve;
using weights::Factor;
using weights::ParamRef;

Curve readCurve(TomlTable& t) {
  Curve c;
  const std::string kind = t.choice("curve", {"box", "trapezoid", "bump", "points"}, "box");
  if (kind == "trapezoid") {
    c.kind = Curve::Kind::Trapezoid;
    if (auto r = t.optNumbers("ramp", 2)) {
      c.rampLow = (*r)[0];
      c.rampHigh = (*r)[1];
      if (c.rampLow < 0 || c.rampHigh < 0 || c.rampLow + c.rampHigh > 1.0)
        t.fail("ramp", "expected [low, high] ramp widths >= 0 that add up to at most 1");
    }
  } else if (kind == "bump") {
    c.kind = Curve::Kind::Bump;
  } else if (kind == "points") {
    c.kind = Curve::Kind::Points;
    auto flat = t.optNumbers("points");
    if (!flat) t.fail("curve", "a \"points\" curve needs points = [t0, w0, t1, w1, ...]");
    if (flat->size() < 4 || flat->size() % 2)
      t.fail("points", "expected pairs t, w: [t0, w0, t1, w1, ...] with at least two points");
    for (std::size_t i = 0; i < flat->size(); i += 2) {
      const double tt = (*flat)[i], w = (*flat)[i + 1];
      if (tt < 0 || tt > 1) t.fail("points", "point t values must lie in 0..1");
      if (w < 0) t.fail("points", "point weights must be >= 0");
      if (!c.points.empty() && tt <= c.points.back().first)
        t.fail("points", "curve points out of order: t must increase strictly");
      c.points.emplace_back(tt, w);
    }
  }
  if (kind != "trapezoid" && t.has("ramp")) t.fail("ramp", "ramp belongs to curve = \"trapezoid\"");
  if (kind != "points" && t.has("points")) t.fail("points", "points belong to curve = \"points\"");
  return c;
}

Factor readFactor(TomlTable& t, const Scene& s, const std::string& object, std::size_t index) {
  Factor f;
  const std::string param = t.choice(
      "param", {"elevation", "slope", "aspect", "shore_distance", "class", "custom", "spread"}, "");
  if (param.empty()) throw InputError(t.whereTable() + ": missing key 'param'");
  auto range = [&](double lo, double hi, bool needed) {
    auto mn = t.optNumber("min"), mx = t.optNumber("max");
    if (needed && (!mn || !mx))
      throw InputError(t.whereTable() + ": a \"" + param + "\" factor needs min and max");
    f.min = mn.value_or(lo);
    f.max = mx.value_or(hi);
    if (f.param.circular()) {
      if (f.min < 0 || f.min > 360 || f.max < 0 || f.max > 360 || f.min == f.max)
        t.fail("min", "expected aspect min and max in 0..360 (min > max wraps through north)");
    } else if (!(f.max > f.min)) {
      char got[96];
      std::snprintf(got, sizeof got, "got min %g, max %g", f.min, f.max);
      t.fail("max", std::string("inverted range: expected min < max, ") + got);
    }
  };
  if (param == "elevation") {
    f.param.kind = ParamRef::Kind::Elevation;
    range(0, 0, true);
  } else if (param == "slope") {
    f.param.kind = ParamRef::Kind::Slope;
    range(0, 90, true);
    if (f.min < 0 || f.max > 90) t.fail("max", "slope ranges lie in 0..90 degrees");
  } else if (param == "aspect") {
    f.param.kind = ParamRef::Kind::Aspect;
    range(0, 0, true);
  } else if (param == "shore_distance") {
    f.param.kind = ParamRef::Kind::ShoreDistance;
    range(0, 0, true);
  } else if (param == "custom") {
    f.param.kind = ParamRef::Kind::Custom;
    f.param.custom = t.string("raster");
    bool known = false;
    for (const auto& r : s.georeference.rasters)
      known = known || r.name == f.param.custom;
    if (!known) t.fail("raster", "no [[rasters]] entry is named \"" + f.param.custom + "\"");
    range(0, 0, true);
  } else if (param == "class") {
    f.param.kind = ParamRef::Kind::Class;
    const auto& classes = s.classify.classes.classes;
    if (auto names = t.optStrings("classes"))
      for (const auto& n : *names) {
        int idx = -1;
        for (std::size_t k = 0; k < classes.size(); ++k)
          if (classes[k].name == n) idx = int(k);
        if (idx < 0 && scene::isPresetSource(t.sourceOf("classes"))) {
          // A preset's class the scene replaced: its cover's classes instead.
          if (const auto cover = classify::coverFromName(scene::presetClassCover(s.preset, n)))
            for (std::size_t k = 0; k < classes.size(); ++k)
              if (classes[k].cover == *cover &&
                  std::find(f.param.classes.begin(), f.param.classes.end(), int(k)) ==
                      f.param.classes.end())
                f.param.classes.push_back(int(k));
          continue;
        }
        if (idx < 0) t.fail("classes", "no class is named \"" + n + "\"");
        f.param.classes.push_back(idx);
      }
    if (auto covers = t.optStrings("covers"))
      for (const auto& n : *covers) {
        const auto cover = classify::coverFromName(n);
        if (!cover) t.fail("covers", "unknown cover type \"" + n + "\"");
        for (std::size_t k = 0; k < classes.size(); ++k)
          if (classes[k].cover == *cover &&
              std::find(f.param.classes.begin(), f.param.classes.end(), int(k)) ==
                  f.param.classes.end())
            f.param.classes.push_back(int(k));
      }
    if (!t.has("classes") && !t.has("covers"))
      throw InputError(t.whereTable() +
                       ": a \"class\" factor needs classes = [...] or covers = [...]");
    std::sort(f.param.classes.begin(), f.param.classes.end());
  } else { // spread
    f.param.kind = ParamRef::Kind::Spread;
    f.param.spread.scaleM = t.number("scale_m", 200.0);
    t.requirePositive("scale_m", f.param.spread.scaleM);
    f.param.spread.octaves = int(t.integer("octaves", 4));
    if (f.param.spread.octaves < 1 || f.param.spread.octaves > 12)
      t.fail("octaves", "expected 1..12");
    const double threshold = t.number("threshold", 0.4);
    t.requireRange("threshold", threshold, 0.0, 0.99);
    f.min = threshold;
    f.max = 1.0;
    f.param.spreadSeed = objectSeed(s.seed, object, 0x5350524541440000ull + index);
    // A soft edge by default, so patches fade out instead of ending hard.
    f.curve.kind = Curve::Kind::Trapezoid;
    f.curve.rampLow = 0.25;
    f.curve.rampHigh = 0.0;
    if (t.has("curve")) f.curve = readCurve(t);
    t.finish();
    return f;
  }
  f.curve = readCurve(t);
  t.finish();
  return f;
}

} // namespace

weights::WeightSpec readWeights(TomlTable& object, const Scene& s, const std::string& name) {
  weights::WeightSpec spec;
  spec.name = name;
  std::size_t i = 0;
  for (TomlTable& t : object.tables("weights"))
    spec.factors.push_back(readFactor(t, s, name, i++));
  return spec;
}

} // namespace macchia::scene
