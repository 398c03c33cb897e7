#include "stages/osm_roads.hpp"

#include "stages/osm_values.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia {

namespace {
struct ClassLook {
  const char* name;
  double widthM;
  town::Surface surface;
  int rank; // wider classes a little higher where ribbons cross (no z-fighting)
};
using S = town::Surface;
// Carriageway widths as drawn (one OSM way: a motorway's is one direction).
constexpr ClassLook kClasses[] = {{"motorway", 9.0, S::Asphalt, 9},
                                  {"trunk", 8.5, S::Asphalt, 8},
                                  {"primary", 8.0, S::Asphalt, 7},
                                  {"secondary", 7.0, S::Asphalt, 6},
                                  {"tertiary", 6.5, S::Asphalt, 5},
                                  {"motorway_link", 5.0, S::Asphalt, 4},
                                  {"trunk_link", 5.0, S::Asphalt, 4},
                                  {"primary_link", 5.0, S::Asphalt, 4},
                                  {"secondary_link", 5.0, S::Asphalt, 4},
                                  {"tertiary_link", 5.0, S::Asphalt, 4},
                                  {"unclassified", 5.0, S::Asphalt, 4},
                                  {"residential", 5.5, S::Asphalt, 4},
                                  {"road", 5.0, S::Asphalt, 4},
                                  {"living_street", 4.5, S::PavingStones, 3},
                                  {"busway", 4.0, S::Asphalt, 3},
                                  {"service", 3.5, S::Asphalt, 3},
                                  {"raceway", 8.0, S::Asphalt, 3},
                                  {"escape", 4.0, S::Gravel, 2},
                                  {"construction", 5.0, S::Gravel, 2},
                                  {"pedestrian", 5.0, S::PavingStones, 2},
                                  {"track", 3.0, S::Dirt, 1},
                                  {"cycleway", 2.0, S::Asphalt, 1},
                                  {"footway", 2.0, S::PavingStones, 0},
                                  {"steps", 2.0, S::PavingStones, 0},
                                  {"path", 1.5, S::Dirt, 0},
                                  {"bridleway", 2.0, S::Dirt, 0},
                                  {"corridor", 1.5, S::PavingStones, 0}};

const ClassLook* classOf(const std::string& h) {
  for (const ClassLook& c : kClasses)
    if (h == c.name) return &c;
  return nullptr;
}

std::optional<town::Surface> surfaceTag(const std::string& v) {
  const std::string s = lower(trim(v));
  for (const char* a : {"asphalt", "paved", "concrete", "concrete:plates", "concrete:lanes",
                        "chipseal", "metal", "wood", "tartan"})
    if (s == a) return S::Asphalt;
  for (const char* a : {"paving_stones", "sett", "cobblestone", "unhewn_cobblestone", "bricks",
                        "stone", "marble", "grass_paver"})
    if (s == a) return S::PavingStones;
  for (const char* a : {"gravel", "fine_gravel", "compacted", "pebblestone", "rock", "shells"})
    if (s == a) return S::Gravel;
  for (const char* a : {"dirt", "ground", "earth", "mud", "sand", "grass", "unpaved", "soil"})
    if (s == a) return S::Dirt;
  return std::nullopt;
}

// Clips segment a-b to the box (Liang-Barsky); false when it lies outside.
bool clip(double& ax, double& ay, double& bx, double& by, double x0, double y0, double x1,
          double y1) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - x0, x1 - ax, ay - y0, y1 - ay};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0)
      t0 = std::max(t0, t);
    else
      t1 = std::min(t1, t);
    if (t0 > t1) return false;
  }
  // Ends inside stay exactly as they are (the next segment starts there).
  const double nax = t0 > 0 ? ax + t0 * dx : ax, nay = t0 > 0 ? ay + t0 * dy : ay;
  if (t1 < 1) bx = ax + t1 * dx, by = ay + t1 * dy;
  ax = nax, ay = nay;
  return true;
}

struct Emit {
  town::Road& r;
  std::uint32_t vertex(double x, double y, double z, double nx, double ny, double nz, double along,
                       double across) {
    const double l = std::sqrt(nx * nx + ny * ny + nz * nz);
    r.vertices.push_back({float(x), float(y), float(z), float(nx / l), float(ny / l), float(nz / l),
                          float(along), float(across)});
    return std::uint32_t(r.vertices.size() - 1);
  }
  // A quad a-b-c-d, turned to face along its vertices' normal.
  void quad(std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const auto& va = r.vertices[a];
    const auto& vb = r.vertices[b];
    const auto& vc = r.vertices[c];
    const double ux = vb.x - va.x, uy = vb.y - va.y, uz = vb.z - va.z, wx = vc.x - va.x,
                 wy = vc.y - va.y, wz = vc.z - va.z;
    const double nx = uy * wz - uz * wy, ny = uz * wx - ux * wz, nz = ux * wy - uy * wx;
    if (nx * va.nx + ny * va.ny + nz * va.nz < 0) std::swap(b, d);
    r.indices.insert(r.indices.end(), {a, b, c, a, c, d});
  }
};
} // namespace

double highwayWidthM(const std::string& highway) {
  const ClassLook* c = classOf(highway);
  return c ? c->widthM : 4.0;
}

town::Surface highwaySurface(const std::string& highway) {
  const ClassLook* c = classOf(highway);
  return c ? c->surface : S::Asphalt;
}

OsmRoads osmRoads(const OsmLayer& osm, const geo::GridSpec& g) {
  return osmRoads(osm, g.xMinM, g.yMinM(), g.xMaxM(), g.yMaxM);
}

OsmRoads osmRoads(const OsmLayer& osm, double x0, double y0, double x1, double y1) {
  const auto t0 = std::chrono::steady_clock::now();
  OsmRoads out;
  OsmRoadStats& st = out.stats;
  for (const OsmWay& w : osm.highways) {
    ++st.ways;
    const std::string highway = *w.tags.get("highway");
    const std::string* tunnel = w.tags.get("tunnel");
    const std::string* covered = w.tags.get("covered");
    if ((tunnel && *tunnel != "no") || (covered && *covered == "yes")) {
      ++st.tunnels;
      continue;
    }
    town::Road proto;
    proto.osmId = w.id;
    proto.highway = highway.substr(0, 64);
    double width = highwayWidthM(highway);
    if (const std::string* v = w.tags.get("width")) {
      const auto m = metres(*v);
      if (m && *m >= 0.5 && *m <= 60)
        width = *m;
      else
        ++st.badTags;
    } else if (const std::string* v = w.tags.get("lanes")) {
      std::string rest;
      const auto n = leadingNumber(*v, rest);
      if (n && rest.empty() && *n >= 1 && *n <= 16)
        width = std::round(*n) * kLaneWidthM;
      else
        ++st.badTags;
    }
    proto.widthM = float(width);
    proto.surface = highwaySurface(highway);
    if (const std::string* v = w.tags.get("surface"))
      if (const auto s = surfaceTag(*v)) proto.surface = *s;
    const std::string* bridge = w.tags.get("bridge");
    proto.bridge = bridge && *bridge != "no";
    // Pieces inside the frame.
    std::vector<std::array<float, 2>> piece;
    auto flush = [&] {
      if (piece.size() >= 2) {
        town::Road r = proto;
        r.line = std::move(piece);
        out.roads.push_back(std::move(r));
      }
      piece.clear();
    };
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) {
      double ax = w.points[i].x, ay = w.points[i].y, bx = w.points[i + 1].x, by = w.points[i + 1].y;
      const double ox = bx, oy = by;
      if (!clip(ax, ay, bx, by, x0, y0, x1, y1)) {
        flush();
        continue;
      }
      const std::array<float, 2> a{float(ax), float(ay)}, b{float(bx), float(by)};
      if (piece.empty() || piece.back() != a) {
        flush();
        piece.push_back(a);
      }
      piece.push_back(b);
      if (bx != ox || by != oy) flush(); // it leaves the frame here
    }
    flush();
  }
  for (const town::Road& r : out.roads) {
    ++st.drawn;
    st.bridges += r.bridge;
    const double l = r.lengthM();
    st.lengthM += l;
    st.lengthByClassM[r.highway] += l;
    st.lengthBySurfaceM[town::surfaceName(r.surface)] += l;
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void meshRoads(OsmRoads& roads, const geo::TerrainSurface& ground) {
  const auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(std::size_t(0), roads.roads.size(), [&](std::size_t ri) {
    town::Road& r = roads.roads[ri];
    r.vertices.clear(), r.indices.clear();
    // The centre line every kRoadStepM at most, and how far along each point is.
    std::vector<std::array<double, 2>> p;
    std::vector<double> s;
    for (std::size_t i = 0; i + 1 < r.line.size(); ++i) {
      const double ax = r.line[i][0], ay = r.line[i][1], bx = r.line[i + 1][0],
                   by = r.line[i + 1][1];
      const double l = std::hypot(bx - ax, by - ay);
      if (l < 1e-3) continue;
      const int n = std::max(1, int(std::ceil(l / kRoadStepM)));
      for (int k = 0; k < n; ++k)
        p.push_back({ax + (bx - ax) * k / n, ay + (by - ay) * k / n});
    }
    if (p.empty()) return;
    p.push_back({r.line.back()[0], r.line.back()[1]});
    for (std::size_t i = 0; i < p.size(); ++i)
      s.push_back(i == 0 ? 0.0
                         : s.back() + std::hypot(p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1]));
    const std::size_t n = p.size();
    const double hw = 0.5 * r.widthM;
    const ClassLook* look = classOf(r.highway);
    const double lift = kRoadLiftM + 0.01 * (look ? look->rank : 0);
    std::vector<std::array<double, 2>> left(n), right(n);
    std::vector<double> h(n), gl(n), gr(n);
    for (std::size_t i = 0; i < n; ++i) {
      // The mitred offset: the mean of the segments' normals, at most twice out.
      auto normal = [&](std::size_t a, std::size_t b) {
        const double dx = p[b][0] - p[a][0], dy = p[b][1] - p[a][1], l = std::hypot(dx, dy);
        return std::array<double, 2>{-dy / l, dx / l};
      };
      const auto nb = normal(i == 0 ? 0 : i - 1, i == 0 ? 1 : i);
      const auto na = normal(i + 1 == n ? n - 2 : i, i + 1 == n ? n - 1 : i + 1);
      double mx = nb[0] + na[0], my = nb[1] + na[1];
      const double ml = std::hypot(mx, my);
      if (ml < 1e-6)
        mx = na[0], my = na[1];
      else
        mx /= ml, my /= ml;
      const double scale = std::min(2.0, 1.0 / std::max(0.5, mx * na[0] + my * na[1]));
      left[i] = {p[i][0] + mx * hw * scale, p[i][1] + my * hw * scale};
      right[i] = {p[i][0] - mx * hw * scale, p[i][1] - my * hw * scale};
      gl[i] = ground.terrainM(left[i][0], left[i][1]);
      gr[i] = ground.terrainM(right[i][0], right[i][1]);
      h[i] = std::max({ground.terrainM(p[i][0], p[i][1]), gl[i], gr[i]}) + lift;
    }
    if (r.bridge) // straight between its ends over the valley
      for (std::size_t i = 0; i < n; ++i)
        h[i] = h[0] + (h[n - 1] - h[0]) * (s.back() > 0 ? s[i] / s.back() : 0.0);
    Emit e{r};
    std::vector<std::uint32_t> topL(n), topR(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Level across, sloped along: the normal leans back against the climb.
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
      const double ds = std::max(1e-3, s[b] - s[a]), climb = (h[b] - h[a]) / ds;
      const double tx = (p[b][0] - p[a][0]) / ds, ty = (p[b][1] - p[a][1]) / ds;
      topL[i] = e.vertex(left[i][0], left[i][1], h[i], -climb * tx, -climb * ty, 1, s[i], hw);
      topR[i] = e.vertex(right[i][0], right[i][1], h[i], -climb * tx, -climb * ty, 1, s[i], -hw);
    }
    for (std::size_t i = 0; i + 1 < n; ++i)
      e.quad(topL[i], topR[i], topR[i + 1], topL[i + 1]);
    // Kerbs (a bridge: the deck's sides and underside) down each edge.
    for (int side = 0; side < 2; ++side) {
      const auto& edge = side == 0 ? left : right;
      const auto& g = side == 0 ? gl : gr;
      std::vector<std::uint32_t> up(n), down(n);
      for (std::size_t i = 0; i < n; ++i) {
        const double ox = edge[i][0] - p[i][0], oy = edge[i][1] - p[i][1];
        const double foot = r.bridge ? h[i] - kBridgeDeckM : std::min(h[i], g[i]) - 0.3;
        const double across = side == 0 ? hw : -hw;
        up[i] = e.vertex(edge[i][0], edge[i][1], h[i], ox, oy, 0, s[i], across);
        down[i] = e.vertex(edge[i][0], edge[i][1], foot, ox, oy, 0, s[i], across);
      }
      for (std::size_t i = 0; i + 1 < n; ++i)
        e.quad(up[i], down[i], down[i + 1], up[i + 1]);
    }
    if (r.bridge) {
      std::vector<std::uint32_t> bl(n), br(n);
      for (std::size_t i = 0; i < n; ++i) {
        bl[i] = e.vertex(left[i][0], left[i][1], h[i] - kBridgeDeckM, 0, 0, -1, s[i], hw);
        br[i] = e.vertex(right[i][0], right[i][1], h[i] - kBridgeDeckM, 0, 0, -1, s[i], -hw);
      }
      for (std::size_t i = 0; i + 1 < n; ++i)
        e.quad(bl[i], br[i], br[i + 1], bl[i + 1]);
    }
  });
  roads.stats.seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

RoadsCleared clearRoads(const std::vector<town::Road>& roads, Scattering* cover, Town* town,
                        const std::vector<OsmTree>* keep) {
  RoadsCleared out;
  if (roads.empty()) return out;
  // Segments by 32 m cell, each in every cell its band (half width) reaches.
  constexpr double kCell = 32.0;
  struct Seg {
    float ax, ay, bx, by, hw;
  };
  std::map<std::pair<int, int>, std::vector<Seg>> cells;
  for (const town::Road& r : roads) {
    const double hw = 0.5 * r.widthM;
    for (std::size_t i = 0; i + 1 < r.line.size(); ++i) {
      const Seg sg{r.line[i][0], r.line[i][1], r.line[i + 1][0], r.line[i + 1][1], float(hw)};
      const int c0 = int(std::floor((std::min(sg.ax, sg.bx) - hw) / kCell)),
                c1 = int(std::floor((std::max(sg.ax, sg.bx) + hw) / kCell)),
                r0 = int(std::floor((std::min(sg.ay, sg.by) - hw) / kCell)),
                r1 = int(std::floor((std::max(sg.ay, sg.by) + hw) / kCell));
      for (int cr = r0; cr <= r1; ++cr)
        for (int cc = c0; cc <= c1; ++cc)
          cells[{cc, cr}].push_back(sg);
    }
  }
  // Whether (x, y) lies within a road's half width plus `margin` of its line.
  const auto onRoad = [&](double x, double y, double margin) {
    const int c0 = int(std::floor((x - margin) / kCell)),
              c1 = int(std::floor((x + margin) / kCell)),
              r0 = int(std::floor((y - margin) / kCell)),
              r1 = int(std::floor((y + margin) / kCell));
    for (int cr = r0; cr <= r1; ++cr)
      for (int cc = c0; cc <= c1; ++cc) {
        const auto it = cells.find({cc, cr});
        if (it == cells.end()) continue;
        for (const Seg& sg : it->second) {
          const double dx = sg.bx - sg.ax, dy = sg.by - sg.ay, l2 = dx * dx + dy * dy;
          const double t =
              l2 > 0 ? std::clamp(((x - sg.ax) * dx + (y - sg.ay) * dy) / l2, 0.0, 1.0) : 0.0;
          const double d = std::hypot(sg.ax + t * dx - x, sg.ay + t * dy - y);
          if (d < sg.hw + margin) return true;
        }
      }
    return false;
  };
  if (cover) {
    // The tagged trees stand where they are (street trees line the roads).
    std::map<std::pair<float, float>, int> tagged;
    if (keep)
      for (const OsmTree& t : *keep)
        tagged[{float(t.at.x), float(t.at.y)}] = 1;
    const std::size_t before = cover->plants.size();
    std::erase_if(cover->plants, [&](const scatter::Plant& p) {
      return !tagged.count({p.x, p.y}) && onRoad(p.x, p.y, p.radiusM);
    });
    out.plants = before - cover->plants.size();
    const scatter::RegionGrid& rg = cover->grass.regions;
    std::vector<std::size_t> removed(std::size_t(rg.count()), 0);
    tbb::parallel_for(0, rg.count(), [&](int region) {
      auto& list = cover->grass.perRegion[std::size_t(region)];
      const std::size_t n = list.size();
      std::erase_if(list, [&](const scatter::GrassInstance& gi) {
        const auto xy = cover->grass.position(region, gi);
        return onRoad(xy[0], xy[1], 0.0);
      });
      removed[std::size_t(region)] = n - list.size();
    });
    for (std::size_t k : removed)
      out.grass += k;
  }
  if (town) {
    // A generated building reaching within a half width: any point of its
    // outline (every metre) or its centre on the road band.
    const std::size_t before = town->buildings.size();
    std::erase_if(town->buildings, [&](const town::Building& b) {
      const auto c = b.corners();
      if (onRoad(b.x, b.y, 0.0)) return true;
      for (std::size_t k = 0; k < 4; ++k) {
        const auto& a = c[k];
        const auto& d = c[(k + 1) % 4];
        const double l = std::hypot(d[0] - a[0], d[1] - a[1]);
        const int steps = std::max(1, int(std::ceil(l)));
        for (int i = 0; i < steps; ++i)
          if (onRoad(a[0] + (d[0] - a[0]) * i / steps, a[1] + (d[1] - a[1]) * i / steps, 0.0))
            return true;
      }
      return false;
    });
    out.buildings = before - town->buildings.size();
  }
  return out;
}

} // namespace macchia
