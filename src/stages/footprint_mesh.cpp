#include "stages/footprint_mesh.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/create_straight_skeleton_from_polygon_with_holes_2.h>
#include <CGAL/min_quadrilateral_2.h>
#include <algorithm>
#include <cmath>
#include <list>
#include <optional>

namespace macchia::town {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = K::Point_2;
struct FaceInfo {
  int nesting = -1;
  bool inside() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// OSM rings may cross themselves or each other, and a gable's ridge crosses
// the rings: crossings become vertices (exact predicates, rounded points).
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// The triangles of the region the rings enclose (even-odd), with extra
// constraint segments splitting it (a ridge).
std::vector<std::array<P2, 3>> triangulate(const std::vector<Ring2>& rings,
                                           const std::vector<std::array<P2, 2>>& cuts = {}) {
  Cdt cdt;
  for (const Ring2& r : rings)
    for (std::size_t i = 0; i < r.size(); ++i) {
      const auto& a = r[i];
      const auto& b = r[(i + 1) % r.size()];
      if (a != b) cdt.insert_constraint(P2(a[0], a[1]), P2(b[0], b[1]));
    }
  for (const auto& c : cuts)
    cdt.insert_constraint(c[0], c[1]);
  // Nesting by flood fill across constrained edges (CGAL's polygon example):
  // a region's parity says whether it is inside. Cuts are not ring edges, so
  // crossing one keeps the nesting: only ring edges count as borders.
  auto isRingEdge = [&](Cdt::Face_handle f, int k) {
    if (!cdt.is_constrained({f, k})) return false;
    if (cuts.empty()) return true;
    const P2 a = f->vertex(Cdt::cw(k))->point(), b = f->vertex(Cdt::ccw(k))->point();
    const P2 m = CGAL::midpoint(a, b);
    for (const auto& c : cuts)
      if (CGAL::squared_distance(K::Segment_2(c[0], c[1]), m) < 1e-10) return false;
    return true;
  };
  std::list<Cdt::Edge> border;
  auto fill = [&](Cdt::Face_handle start, int index) {
    std::list<Cdt::Face_handle> queue{start};
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = index;
      for (int k = 0; k < 3; ++k) {
        Cdt::Face_handle n = f->neighbor(k);
        if (n->info().nesting != -1) continue;
        if (isRingEdge(f, k))
          border.push_back({f, k});
        else
          queue.push_back(n);
      }
    }
  };
  fill(cdt.infinite_face(), 0);
  while (!border.empty()) {
    const Cdt::Edge e = border.front();
    border.pop_front();
    Cdt::Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) fill(n, e.first->info().nesting + 1);
  }
  std::vector<std::array<P2, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().inside())
      out.push_back({f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()});
  return out;
}

struct Mesher {
  Footprint& f;
  void vertex(double x, double y, double z, const std::array<double, 3>& n, float along,
              FaceKind kind) {
    FootprintVertex v;
    v.x = float(x), v.y = float(y), v.z = float(z);
    v.nx = float(n[0]), v.ny = float(n[1]), v.nz = float(n[2]);
    v.along = along, v.kind = kind;
    f.vertices.push_back(v);
  }
  // A triangle lifted by `height`, counter-clockwise seen from above, its own
  // flat normal.
  template <class H> void roofTriangle(const std::array<P2, 3>& t, H&& height, FaceKind kind) {
    std::array<std::array<double, 3>, 3> p;
    for (int k = 0; k < 3; ++k)
      p[std::size_t(k)] = {t[std::size_t(k)].x(), t[std::size_t(k)].y(),
                           height(t[std::size_t(k)].x(), t[std::size_t(k)].y())};
    const std::array<double, 3> u{p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]},
        w{p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    std::array<double, 3> n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                            u[0] * w[1] - u[1] * w[0]};
    if (n[2] < 0) std::swap(p[1], p[2]), n = {-n[0], -n[1], -n[2]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(l > 1e-12)) return; // degenerate
    for (double& c : n)
      c /= l;
    const auto base = std::uint32_t(f.vertices.size());
    for (const auto& q : p)
      vertex(q[0], q[1], q[2], n, 0, kind);
    f.indices.insert(f.indices.end(), {base, base + 1, base + 2});
  }
  // Walls round every ring, from the bottom to `top` at each point.
  template <class H> void walls(const std::vector<Ring2>& rings, H&& top) {
    for (const Ring2& r : rings) {
      double along = 0;
      for (std::size_t i = 0; i < r.size(); ++i) {
        const auto& a = r[i];
        const auto& b = r[(i + 1) % r.size()];
        const double dx = double(b[0]) - a[0], dy = double(b[1]) - a[1], l = std::hypot(dx, dy);
        if (l < 1e-6) continue;
        const std::array<double, 3> n{dy / l, -dx / l, 0.0}; // outward: the building on the left
        const auto base = std::uint32_t(f.vertices.size());
        vertex(a[0], a[1], f.bottomM, n, float(along), FaceKind::Wall);
        vertex(b[0], b[1], f.bottomM, n, float(along + l), FaceKind::Wall);
        vertex(b[0], b[1], top(b[0], b[1]), n, float(along + l), FaceKind::Wall);
        vertex(a[0], a[1], top(a[0], a[1]), n, float(along), FaceKind::Wall);
        f.indices.insert(f.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        along += l;
      }
    }
  }
};

bool hipped(Footprint& f, const std::vector<Ring2>& rings) {
  using Polygon = CGAL::Polygon_2<K>;
  using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
  // The skeleton wants simple rings; beyond a few hundred points a roof's
  // detail is no longer seen, and the skeleton's cost grows.
  std::size_t points = 0;
  auto polygon = [&](const Ring2& r) {
    Polygon p;
    for (const auto& q : r)
      p.push_back(P2(q[0], q[1]));
    points += r.size();
    return p;
  };
  Polygon outer = polygon(rings[0]);
  if (!outer.is_simple() || outer.orientation() != CGAL::COUNTERCLOCKWISE) return false;
  PolygonWithHoles pwh(outer);
  for (std::size_t k = 1; k < rings.size(); ++k) {
    Polygon h = polygon(rings[k]);
    if (!h.is_simple()) return false;
    if (h.orientation() != CGAL::CLOCKWISE) h.reverse_orientation();
    pwh.add_hole(h);
  }
  if (points > 300) return false;
  boost::shared_ptr<CGAL::Straight_skeleton_2<K>> ss;
  try {
    ss = CGAL::create_interior_straight_skeleton_2(pwh, K());
  } catch (const std::exception&) {
    return false;
  }
  if (!ss) return false;
  double maxTime = 0;
  for (auto v = ss->vertices_begin(); v != ss->vertices_end(); ++v)
    maxTime = std::max(maxTime, double(v->time()));
  if (!(maxTime > 0)) return false;
  const double rise = (f.topM - f.eavesM) / maxTime; // metres up per metre in
  Mesher m{f};
  const std::size_t keep = f.vertices.size(), keepIdx = f.indices.size();
  for (auto face = ss->faces_begin(); face != ss->faces_end(); ++face) {
    Ring2 ring;
    std::vector<double> times;
    auto h = face->halfedge();
    const auto start = h;
    do {
      ring.push_back({float(h->vertex()->point().x()), float(h->vertex()->point().y())});
      h = h->next();
    } while (h != start);
    if (ring.size() < 3) continue;
    // Heights by the time of the nearest skeleton vertex: each triangle's
    // corners are the face's vertices, or crossings the CDT made of them.
    auto timeAt = [&](double x, double y) {
      double best = 1e300, t = 0;
      auto g = start;
      do {
        const double dx = g->vertex()->point().x() - x, dy = g->vertex()->point().y() - y;
        if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, t = g->vertex()->time();
        g = g->next();
      } while (g != start);
      return t;
    };
    for (const auto& t : triangulate({ring}))
      m.roofTriangle(
          t, [&](double x, double y) { return f.eavesM + rise * timeAt(x, y); }, FaceKind::Roof);
  }
  if (f.indices.size() == keepIdx) {
    f.vertices.resize(keep);
    return false;
  }
  return true;
}

// The ridge of a gabled roof: the centre line of the smallest rectangle round
// the outer ring, along its long side. Returns centre, long axis, across axis
// (unit) and the half depth.
struct Ridge {
  double cx, cy, ux, uy, vx, vy, halfLong, halfDepth;
};
std::optional<Ridge> ridgeOf(const Ring2& outer) {
  std::vector<P2> pts, hull;
  for (const auto& q : outer)
    pts.emplace_back(q[0], q[1]);
  CGAL::convex_hull_2(pts.begin(), pts.end(), std::back_inserter(hull));
  if (hull.size() < 3) return std::nullopt;
  std::vector<P2> rect;
  CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(rect));
  if (rect.size() != 4) return std::nullopt;
  const double ax = rect[1].x() - rect[0].x(), ay = rect[1].y() - rect[0].y(),
               bx = rect[2].x() - rect[1].x(), by = rect[2].y() - rect[1].y();
  const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
  if (la < 1e-3 || lb < 1e-3) return std::nullopt;
  Ridge r;
  r.cx = 0.25 * (rect[0].x() + rect[1].x() + rect[2].x() + rect[3].x());
  r.cy = 0.25 * (rect[0].y() + rect[1].y() + rect[2].y() + rect[3].y());
  if (la >= lb)
    r.ux = ax / la, r.uy = ay / la, r.halfLong = 0.5 * la, r.halfDepth = 0.5 * lb;
  else
    r.ux = bx / lb, r.uy = by / lb, r.halfLong = 0.5 * lb, r.halfDepth = 0.5 * la;
  r.vx = -r.uy, r.vy = r.ux;
  return r;
}

} // namespace

std::vector<Ring2> cleanRings(const std::vector<Ring2>& rings) {
  std::vector<Ring2> out;
  for (std::size_t k = 0; k < rings.size(); ++k) {
    Ring2 r;
    for (const auto& p : rings[k])
      if (r.empty() || std::hypot(p[0] - r.back()[0], p[1] - r.back()[1]) >= 0.05f) r.push_back(p);
    while (r.size() > 1 && std::hypot(r[0][0] - r.back()[0], r[0][1] - r.back()[1]) < 0.05f)
      r.pop_back();
    // Collinear points: a triangle of under 1 cm² with its neighbours.
    for (bool changed = true; changed && r.size() >= 3;) {
      changed = false;
      for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
        const auto& a = r[(i + r.size() - 1) % r.size()];
        const auto& b = r[i];
        const auto& c = r[(i + 1) % r.size()];
        const double cross = (double(b[0]) - a[0]) * (double(c[1]) - a[1]) -
                             (double(b[1]) - a[1]) * (double(c[0]) - a[0]);
        if (std::abs(cross) < 2e-4) {
          r.erase(r.begin() + std::ptrdiff_t(i));
          changed = true;
        }
      }
    }
    const double a = r.size() >= 3 ? ringAreaM2(r) : 0.0;
    if (std::abs(a) < 0.5) {
      if (k == 0) return {};
      continue;
    }
    if ((k == 0) != (a > 0)) std::reverse(r.begin(), r.end());
    out.push_back(std::move(r));
  }
  return out;
}

bool meshFootprint(Footprint& f) {
  f.vertices.clear();
  f.indices.clear();
  const std::vector<Ring2> rings = cleanRings(f.rings);
  if (rings.empty()) return false;
  Mesher m{f};
  const double eaves = f.eavesM;
  if (f.roof == RoofShape::Hipped && f.topM > f.eavesM) {
    m.walls(rings, [&](double, double) { return eaves; });
    if (hipped(f, rings)) return true;
    f.roof = RoofShape::Flat; // walls stay; a flat top over them
  }
  if (f.roof == RoofShape::Gabled && f.topM > f.eavesM) {
    if (const auto r = ridgeOf(rings[0])) {
      const double rise = f.topM - f.eavesM;
      const auto z = [&, r = *r](double x, double y) {
        const double across = std::abs((x - r.cx) * r.vx + (y - r.cy) * r.vy);
        return eaves + rise * std::max(0.0, 1.0 - across / r.halfDepth);
      };
      // The rings with a point where they cross the ridge: the gable walls
      // rise to it, the roof's two planes meet on it.
      std::vector<Ring2> split;
      for (const Ring2& ring : rings) {
        Ring2 s;
        for (std::size_t i = 0; i < ring.size(); ++i) {
          const auto& a = ring[i];
          const auto& b = ring[(i + 1) % ring.size()];
          s.push_back(a);
          const double da = (a[0] - r->cx) * r->vx + (a[1] - r->cy) * r->vy,
                       db = (b[0] - r->cx) * r->vx + (b[1] - r->cy) * r->vy;
          if ((da < 0) != (db < 0) && std::abs(da - db) > 1e-9) {
            const double t = da / (da - db);
            s.push_back({float(a[0] + t * (b[0] - a[0])), float(a[1] + t * (b[1] - a[1]))});
          }
        }
        split.push_back(std::move(s));
      }
      // The ridge inside the footprint: between consecutive crossings (ring
      // points already) whose middle is inside, so no new point is made.
      std::vector<std::pair<double, P2>> crossings;
      for (const Ring2& ring : split)
        for (const auto& q : ring)
          if (std::abs((q[0] - r->cx) * r->vx + (q[1] - r->cy) * r->vy) < 1e-4)
            crossings.push_back({(q[0] - r->cx) * r->ux + (q[1] - r->cy) * r->uy, P2(q[0], q[1])});
      std::sort(crossings.begin(), crossings.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      Footprint probe;
      probe.rings = split;
      std::vector<std::array<P2, 2>> ridge;
      for (std::size_t k = 0; k + 1 < crossings.size(); ++k) {
        const P2 a = crossings[k].second, b = crossings[k + 1].second;
        if (crossings[k + 1].first - crossings[k].first < 1e-3) continue;
        const P2 mid = CGAL::midpoint(a, b);
        if (footprintNear(probe, mid.x(), mid.y(), 0)) ridge.push_back({a, b});
      }
      m.walls(split, z);
      for (const auto& t : triangulate(split, ridge))
        m.roofTriangle(t, z, FaceKind::Roof);
      return !f.indices.empty();
    }
    f.roof = RoofShape::Flat;
  }
  if (f.roof == RoofShape::Flat || f.topM <= f.eavesM) {
    if (f.vertices.empty()) m.walls(rings, [&](double, double) { return eaves; });
    f.roof = RoofShape::Flat;
    f.topM = f.eavesM;
    for (const auto& t : triangulate(rings))
      m.roofTriangle(
          t, [&](double, double) { return eaves; }, f.pool ? FaceKind::Water : FaceKind::Terrace);
  }
  return !f.indices.empty();
}

} // namespace macchia::town
