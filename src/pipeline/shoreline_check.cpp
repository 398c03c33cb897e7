#include "pipeline/shoreline_check.hpp"

#include "geo/labelled_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace macchia {

std::vector<std::vector<geo::LocalXY>> readReferenceShoreline(const std::string& path,
                                                              const geo::LocalFrame& frame) {
  std::vector<std::vector<geo::LocalXY>> out;
  for (const auto& line : geo::readLines(path, "sea.reference_shoreline")) {
    out.emplace_back();
    for (const geo::LonLat& p : line)
      out.back().push_back(frame.toLocal(p.lat, p.lon));
  }
  return out;
}

ShorelineDistance shorelineDistance(const std::vector<std::vector<geo::LocalXY>>& reference,
                                    const classify::Coast& coast, const geo::GridSpec& grid) {
  struct Seg {
    geo::LocalXY a, b;
  };
  std::vector<Seg> segs;
  auto addRing = [&](const geo::Ring& ring) {
    for (const auto& part : classify::coastParts(ring, grid))
      for (std::size_t i = 1; i < part.size(); ++i)
        segs.push_back({part[i - 1], part[i]});
  };
  for (const auto& p : coast.land) {
    addRing(p.outer);
    for (const auto& h : p.holes)
      addRing(h);
  }
  auto distance = [&](const geo::LocalXY& q) {
    double best = std::numeric_limits<double>::infinity();
    for (const Seg& s : segs) {
      const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
      const double len2 = dx * dx + dy * dy;
      double t = len2 > 0 ? ((q.x - s.a.x) * dx + (q.y - s.a.y) * dy) / len2 : 0.0;
      t = std::clamp(t, 0.0, 1.0);
      const double ex = s.a.x + t * dx - q.x, ey = s.a.y + t * dy - q.y;
      best = std::min(best, ex * ex + ey * ey);
    }
    return std::sqrt(best);
  };
  ShorelineDistance out;
  std::vector<double> d;
  constexpr double kStepM = 5.0;
  for (const auto& line : reference)
    for (std::size_t i = 1; i < line.size(); ++i) {
      const double dx = line[i].x - line[i - 1].x, dy = line[i].y - line[i - 1].y;
      const double len = std::hypot(dx, dy);
      out.referenceLengthM += len;
      const int steps = std::max(1, int(std::ceil(len / kStepM)));
      for (int k = 0; k < steps; ++k) {
        const double t = double(k) / steps;
        d.push_back(distance({line[i - 1].x + t * dx, line[i - 1].y + t * dy}));
      }
    }
  if (d.empty() || segs.empty()) return out;
  double sum = 0;
  for (double v : d)
    sum += v;
  out.meanM = sum / double(d.size());
  std::sort(d.begin(), d.end());
  out.medianM = d[d.size() / 2];
  out.p90M = d[std::min(d.size() - 1, d.size() * 9 / 10)];
  return out;
}

} // namespace macchia
