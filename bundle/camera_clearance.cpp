#include "bundle/camera_clearance.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace macchia::bundle {

namespace {
// The plants within `reachM` of (x, y): the eye's region and its neighbours.
std::vector<scatter::PlacedPlant> plantsNear(const SceneBundle& s, double x, double y,
                                             double reachM) {
  std::vector<scatter::PlacedPlant> out;
  auto keep = [&](const scatter::PlacedPlant& p) {
    if (std::hypot(p.x - x, p.y - y) <= reachM + p.radiusM) out.push_back(p);
  };
  if (s.cover && s.cover->hasCover()) {
    const scatter::RegionGrid& g = s.cover->regions();
    const int c = int(std::floor((x - g.xMinM) / g.regionM)),
              r = int(std::floor((g.yMaxM - y) / g.regionM));
    const int span = 1 + int(reachM / g.regionM);
    for (int rr = r - span; rr <= r + span; ++rr)
      for (int cc = c - span; cc <= c + span; ++cc)
        if (rr >= 0 && rr < g.rows && cc >= 0 && cc < g.cols)
          for (const auto& p : s.cover->plants(rr * g.cols + cc))
            keep(p);
  } else {
    for (const auto& p : s.plants)
      keep(p);
  }
  return out;
}

bool isTree(const SceneBundle& s, const scatter::PlacedPlant& p) {
  return p.species >= 0 && std::size_t(p.species) < s.species.size() &&
         s.species[std::size_t(p.species)].def.kind == scatter::SpeciesKind::Tree;
}

std::string nameOf(const SceneBundle& s, const scatter::PlacedPlant& p) {
  return p.species >= 0 && std::size_t(p.species) < s.species.size()
             ? s.species[std::size_t(p.species)].def.name
             : "plant";
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

// A plant's crown as an ellipsoid of revolution (margin included): a bush's
// from the ground to its top, a tree's over the upper 60 % of its height.
struct Crown {
  double x, y, zMid, radius, halfHeight;
  bool tree;
  // > 0: how far inside, as a share of the way to the surface.
  double inside(const glm::dvec3& p) const {
    const double u = std::hypot(p.x - x, p.y - y) / radius, w = (p.z - zMid) / halfHeight;
    return 1.0 - (u * u + w * w);
  }
};

Crown crownOf(const SceneBundle& s, const scatter::PlacedPlant& q, double margin) {
  const bool tree = isTree(s, q);
  const double bottom = tree ? 0.4 * q.heightM : 0.0;
  return {q.x,
          q.y,
          q.z + 0.5 * (bottom + q.heightM),
          q.radiusM + margin,
          0.5 * (q.heightM - bottom) + margin,
          tree};
}
} // namespace

Clearance clearOfPlants(const SceneBundle& s, const glm::dvec3& eye, double margin,
                        double maxLift) {
  Clearance out;
  out.position = eye;
  const double agl = eye.z - s.surface().groundM(eye.x, eye.y);
  std::vector<Crown> crowns;
  std::vector<std::string> names;
  for (const auto& q : plantsNear(s, eye.x, eye.y, 30.0)) {
    crowns.push_back(crownOf(s, q, margin));
    names.push_back(nameOf(s, q));
  }
  std::string what;
  glm::dvec3 p = eye;
  // A few rounds: a step out of one bush may land in the next in a thicket.
  for (int round = 0; round < 8; ++round) {
    int in = -1;
    double deepest = 0;
    for (std::size_t k = 0; k < crowns.size(); ++k)
      if (const double v = crowns[k].inside(p); v > deepest) deepest = v, in = int(k);
    if (in < 0) break;
    const Crown& c = crowns[std::size_t(in)];
    if (what.empty()) what = names[std::size_t(in)];
    const double d = std::hypot(p.x - c.x, p.y - c.y);
    const double u = std::min(1.0, d / c.radius),
                 w = std::clamp((p.z - c.zMid) / c.halfHeight, -1.0, 1.0);
    // Over a bush when that is a short climb (maxLift in all, over however
    // many bushes of a thicket); else sideways at this height.
    const double lift = c.zMid + c.halfHeight * std::sqrt(1.0 - u * u) + 1e-3 - p.z;
    if (!c.tree && out.liftedM + lift <= maxLift) {
      p.z += lift;
      out.liftedM += lift;
      continue;
    }
    const glm::dvec2 dir = d > 1e-6 ? glm::dvec2(p.x - c.x, p.y - c.y) / d : glm::dvec2(0, 1);
    const glm::dvec2 to = glm::dvec2(c.x, c.y) + dir * (c.radius * std::sqrt(1.0 - w * w) + 1e-3);
    if (!s.grid.contains(to.x, to.y)) break;
    p.x = to.x, p.y = to.y;
    p.z = s.surface().groundM(p.x, p.y) + agl + out.liftedM;
  }
  // Out of a building: to the nearest side of its footprint, at the same
  // height over the ground (a street, a yard).
  for (const town::Building& b : s.buildings) {
    if (!b.near(p.x, p.y, margin) || p.z > b.eavesM + b.ridgeM() + margin) continue;
    const double c = std::cos(b.headingRad), sn = std::sin(b.headingRad);
    const double u = c * (p.x - b.x) + sn * (p.y - b.y), v = -sn * (p.x - b.x) + c * (p.y - b.y);
    const double hw = 0.5 * b.widthM + margin + 1e-3, hd = 0.5 * b.depthM + margin + 1e-3;
    double nu = u, nv = v;
    if (hw - std::abs(u) < hd - std::abs(v))
      nu = u < 0 ? -hw : hw;
    else
      nv = v < 0 ? -hd : hd;
    const glm::dvec2 to(b.x + c * nu - sn * nv, b.y + sn * nu + c * nv);
    if (!s.grid.contains(to.x, to.y)) break;
    if (what.empty()) what = "building";
    p.x = to.x, p.y = to.y;
    p.z = s.surface().groundM(p.x, p.y) + agl + out.liftedM;
  }
  out.position = p;
  out.movedM = std::hypot(p.x - eye.x, p.y - eye.y);
  if (out.movedM > 0 || out.liftedM > 0) {
    out.note = "camera: kept out of a " + what + ":";
    if (out.movedM > 0) out.note += " moved " + metres(out.movedM) + " m across the ground";
    if (out.movedM > 0 && out.liftedM > 0) out.note += ",";
    if (out.liftedM > 0) out.note += " lifted " + metres(out.liftedM) + " m";
  }
  return out;
}

} // namespace macchia::bundle
