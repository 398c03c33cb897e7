#include "classify/training_samples.hpp"

#include "geo/error.hpp"

#include <cmath>

namespace macchia::classify {

SampleSet trainingSamples(const std::vector<geo::LabelledShape>& shapes, const ClassSet& classes,
                          const std::function<geo::LocalXY(const geo::LonLat&)>& toGrid,
                          const geo::Grid<std::uint8_t>& valid, double blockM,
                          const std::string& file, std::size_t maxPerPolygon) {
  SampleSet out;
  out.perClass.assign(classes.classes.size(), 0);
  const geo::GridSpec& g = valid.spec();
  auto add = [&](std::size_t pixel, int cls) {
    const int c = int(pixel % std::size_t(g.width)), r = int(pixel / std::size_t(g.width));
    out.samples.push_back({pixel, cls, spatialBlock(g.centreX(c), g.centreY(r), blockM)});
    ++out.perClass[std::size_t(cls)];
  };
  for (const geo::LabelledShape& s : shapes) {
    int cls = -1;
    for (std::size_t k = 0; k < classes.classes.size(); ++k)
      if (classes.classes[k].name == s.label) cls = int(k);
    if (cls < 0) {
      std::string names;
      for (const auto& c : classes.classes)
        names += (names.empty() ? "" : ", ") + c.name;
      throw InputError("training: " + file + " feature " + std::to_string(s.feature) +
                       ": class \"" + s.label + "\" is not in the scene's [[classes]] (" + names +
                       ")");
    }
    for (const geo::LonLat& p : s.points) {
      const geo::LocalXY xy = toGrid(p);
      const double fc = std::floor((xy.x - g.xMinM) / g.cellM);
      const double fr = std::floor((g.yMaxM - xy.y) / g.cellM);
      if (!(fc >= 0 && fc < g.width && fr >= 0 && fr < g.height)) {
        ++out.outside;
        continue;
      }
      const std::size_t pixel = std::size_t(fr) * std::size_t(g.width) + std::size_t(fc);
      if (!valid.values()[pixel]) {
        ++out.outside;
        continue;
      }
      add(pixel, cls);
    }
    for (const auto& polygon : s.polygons) {
      std::vector<std::vector<geo::LocalXY>> rings;
      for (const geo::LonLatRing& ring : polygon) {
        rings.emplace_back();
        for (const geo::LonLat& p : ring)
          rings.back().push_back(toGrid(p));
      }
      std::vector<std::size_t> cells = geo::cellsInPolygon(g, rings);
      std::erase_if(cells, [&](std::size_t i) { return !valid.values()[i]; });
      if (cells.empty()) {
        ++out.outside;
        continue;
      }
      const double step = std::max(1.0, double(cells.size()) / double(maxPerPolygon));
      for (double i = 0; i < double(cells.size()); i += step)
        add(cells[std::size_t(i)], cls);
    }
  }
  return out;
}

} // namespace macchia::classify
