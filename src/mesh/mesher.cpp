// Greedy-insertion terrain simplification per tile (Garland & Heckbert 1995)
// on CGAL's Delaunay triangulation. CGAL stays inside this file.
#include "mesh/mesher.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <tbb/parallel_for.h>

namespace macchia::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
struct VertexInfo {
  float z = 0;             // height
  std::uint32_t index = 0; // position in a LOD snapshot
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<std::uint32_t, K>; // scan id, 0 = dead
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using DT = CGAL::Delaunay_triangulation_2<K, Tds>;
using Point = K::Point_2;

// The surface standing above a sample's ceiling: an error beyond any LOD's bound.
constexpr float kNoCeiling = std::numeric_limits<float>::infinity();
constexpr double kOverCeiling = 1e7;
constexpr double kCeilingTolM = 1e-4;

// Heights on the sample lattice (u = column, v = row, both continuous).
struct Lattice {
  const geo::Grid<float>& g;
  int w, h; // the lattice's size: the island's for a window of it
  // Where g's first sample is on the lattice (a window: a tile's heights).
  int du = 0, dv = 0;
  // MeshSettings' water.
  const geo::Grid<std::uint8_t>* sea = nullptr;
  float seaCeiling = kNoCeiling;
  const geo::Grid<std::uint16_t>* lakes = nullptr;
  const std::vector<float>* lakeCeilings = nullptr;
  bool water() const { return sea || lakes; }
  float ceilingAt(int u, int v) const {
    if (sea && (*sea)(u - du, v - dv)) return seaCeiling;
    if (lakes)
      if (const std::uint16_t id = (*lakes)(u - du, v - dv); id && id <= lakeCeilings->size())
        return (*lakeCeilings)[id - 1u];
    return kNoCeiling;
  }
  // The height meshed: a water sample no higher than its ceiling.
  float at(int u, int v) const {
    const float z = g(u - du, v - dv);
    return water() ? std::min(z, ceilingAt(u, v)) : z;
  }
  // Row v's samples from lattice column u on.
  const float* row(int v, int u) const { return g.row(v - dv) + (u - du); }
  // At a point between samples (a tile border's): the lowest ceiling of the
  // samples round it, but never under the point's own height.
  double ceilingNear(double u, double v) const {
    if (!water()) return kNoCeiling;
    const int u0 = std::clamp(int(std::floor(u)), 0, w - 1),
              u1 = std::clamp(int(std::ceil(u)), 0, w - 1);
    const int v0 = std::clamp(int(std::floor(v)), 0, h - 1),
              v1 = std::clamp(int(std::ceil(v)), 0, h - 1);
    const double c =
        std::min({ceilingAt(u0, v0), ceilingAt(u1, v0), ceilingAt(u0, v1), ceilingAt(u1, v1)});
    return std::max(c, height(u, v));
  }
  // Bilinear with the border extended outwards (points beyond the outer samples).
  double height(double u, double v) const {
    u = std::clamp(u, 0.0, double(w - 1));
    v = std::clamp(v, 0.0, double(h - 1));
    const int u0 = std::min(int(u), w - 2 < 0 ? 0 : w - 2),
              v0 = std::min(int(v), h - 2 < 0 ? 0 : h - 2);
    const int u1 = std::min(u0 + 1, w - 1), v1 = std::min(v0 + 1, h - 1);
    const double tu = u - u0, tv = v - v0;
    return (at(u0, v0) * (1 - tu) + at(u1, v0) * tu) * (1 - tv) +
           (at(u0, v1) * (1 - tu) + at(u1, v1) * tu) * tv;
  }
};

struct Pt {
  double u, v, z;
};

// Douglas-Peucker on a polyline parameterised by `t` (u or v along a border),
// keeping `keep` points; vertical error only.
void simplify(const std::vector<Pt>& pts, const std::vector<char>& keep,
              const std::vector<double>& ceiling, double bound, bool alongU, std::vector<Pt>& out) {
  std::vector<char> take(pts.size(), 0);
  take.front() = take.back() = 1;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (keep[i]) take[i] = 1;
  std::vector<std::pair<std::size_t, std::size_t>> stack;
  std::size_t prev = 0;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (take[i]) stack.emplace_back(prev, i), prev = i;
  while (!stack.empty()) {
    auto [a, b] = stack.back();
    stack.pop_back();
    const double ta = alongU ? pts[a].u : pts[a].v, tb = alongU ? pts[b].u : pts[b].v;
    double worst = bound;
    std::size_t at = 0;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double t = alongU ? pts[i].u : pts[i].v;
      const double z = pts[a].z + (pts[b].z - pts[a].z) * (t - ta) / (tb - ta);
      const double e =
          z > ceiling[i] + kCeilingTolM ? kOverCeiling + z - ceiling[i] : std::abs(pts[i].z - z);
      if (e > worst) worst = e, at = i;
    }
    if (at) {
      take[at] = 1;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (take[i]) out.push_back(pts[i]);
}

struct Candidate {
  float error;
  std::uint32_t id;
  DT::Face_handle face;
  int u, v;
  bool operator<(const Candidate& o) const {
    if (error != o.error) return error < o.error;
    return id > o.id; // deterministic: the older face first among equals
  }
};

// The lattice points a tile owns: strictly inside its rectangle (points on a
// border line are the border polyline's).
struct Window {
  int u0, u1, v0, v1; // inclusive
};

// Scans the lattice points inside a triangle: the largest vertical error and where.
struct ScanResult {
  double maxError = -1;
  int u = 0, v = 0;
  double sumSq = 0;
  std::size_t count = 0;
};

template <bool kStats>
ScanResult scanTriangle(const Lattice& L, const Window& win, const Pt& a, const Pt& b,
                        const Pt& c) {
  ScanResult r;
  // Plane z = A u + B v + C.
  const double d = (b.u - a.u) * (c.v - a.v) - (c.u - a.u) * (b.v - a.v);
  if (std::abs(d) < 1e-12) return r;
  const double A = ((b.z - a.z) * (c.v - a.v) - (c.z - a.z) * (b.v - a.v)) / d;
  const double B = ((c.z - a.z) * (b.u - a.u) - (b.z - a.z) * (c.u - a.u)) / d;
  const double C = a.z - A * a.u - B * a.v;
  const double eps = 1e-9;
  const int vmin = std::max(win.v0, int(std::ceil(std::min({a.v, b.v, c.v}) - eps)));
  const int vmax = std::min(win.v1, int(std::floor(std::max({a.v, b.v, c.v}) + eps)));
  // Edges as u(v) = u0 + (v - v0) * slope over [vlo, vhi]; horizontal ones span directly.
  struct Edge {
    double vlo, vhi, u0, v0, slope, ulo, uhi;
    bool flat;
  };
  Edge edges[3];
  const Pt* p[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    const Pt& s = *p[e];
    const Pt& t = *p[(e + 1) % 3];
    Edge& E = edges[e];
    E.vlo = std::min(s.v, t.v) - eps;
    E.vhi = std::max(s.v, t.v) + eps;
    E.flat = std::abs(t.v - s.v) < 1e-12;
    E.u0 = s.u;
    E.v0 = s.v;
    E.slope = E.flat ? 0.0 : (t.u - s.u) / (t.v - s.v);
    E.ulo = std::min(s.u, t.u);
    E.uhi = std::max(s.u, t.u);
  }
  for (int v = vmin; v <= vmax; ++v) {
    double lo = 1e300, hi = -1e300;
    for (const Edge& E : edges) {
      if (v < E.vlo || v > E.vhi) continue;
      if (E.flat) {
        lo = std::min(lo, E.ulo);
        hi = std::max(hi, E.uhi);
      } else {
        const double x = E.u0 + (v - E.v0) * E.slope;
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
    }
    const int u0 = std::max(win.u0, int(std::ceil(lo - eps)));
    const int u1 = std::min(win.u1, int(std::floor(hi + eps)));
    if (u1 < u0) continue;
    const float* row = L.row(v, u0); // row[k]: column u0 + k
    const double z0 = A * u0 + B * v + C;
    if (L.water()) {
      // The meshed height (water under its ceiling); a surface above a
      // sample's ceiling is an error beyond every bound (not in the stats:
      // they measure the surface against the heights). A sample already a
      // vertex meets its ceiling: the tolerance keeps the plane's rounding
      // from picking it again.
      for (int u = u0; u <= u1; ++u) {
        const double p = z0 + A * (u - u0);
        const double top = L.ceilingAt(u, v), z = std::min(double(row[u - u0]), top);
        double e = std::abs(z - p);
        if constexpr (kStats) {
          r.sumSq += e * e;
          ++r.count;
        } else if (p > top + kCeilingTolM) {
          e = kOverCeiling + p - top;
        }
        if (e > r.maxError) r.maxError = e, r.u = u, r.v = v;
      }
      continue;
    }
    if constexpr (kStats) {
      for (int u = u0; u <= u1; ++u) {
        const double e = std::abs(double(row[u - u0]) - (z0 + A * (u - u0)));
        r.sumSq += e * e;
        ++r.count;
        if (e > r.maxError) r.maxError = e, r.u = u, r.v = v;
      }
    } else {
      // The row's maximum first (a reduction the compiler vectorises), then where.
      double m = -1;
      for (int u = u0; u <= u1; ++u)
        m = std::max(m, std::abs(double(row[u - u0]) - (z0 + A * (u - u0))));
      if (m > r.maxError) {
        for (int u = u0; u <= u1; ++u)
          if (std::abs(double(row[u - u0]) - (z0 + A * (u - u0))) == m) {
            r.maxError = m, r.u = u, r.v = v;
            break;
          }
      }
    }
  }
  return r;
}

struct TileJob {
  int col, row;
  double u0, u1, v0, v1;   // tile rectangle in lattice units
  std::vector<Pt> initial; // border polylines + corners + forced points inside
};

struct TileOutput {
  std::vector<TileLod> lods;
  double maxError = 0, sumSq = 0;
  std::size_t samples = 0;
};

TileOutput meshTile(const Lattice& L, const TileJob& job, const std::vector<double>& bounds) {
  DT dt;
  // Initial vertices, in a fixed order (deterministic triangulation).
  DT::Face_handle hint;
  for (const Pt& p : job.initial) {
    auto vh = dt.insert(Point(p.u, p.v), hint);
    vh->info().z = float(p.z);
    hint = vh->face();
  }
  const Window win{
      std::max(0, int(std::floor(job.u0)) + 1), std::min(L.w - 1, int(std::ceil(job.u1)) - 1),
      std::max(0, int(std::floor(job.v0)) + 1), std::min(L.h - 1, int(std::ceil(job.v1)) - 1)};
  std::uint32_t nextId = 1;
  std::priority_queue<Candidate> heap;
  auto pt = [](DT::Vertex_handle v) {
    return Pt{v->point().x(), v->point().y(), double(v->info().z)};
  };
  auto scan = [&](DT::Face_handle f) {
    f->info() = nextId++;
    const ScanResult s =
        scanTriangle<false>(L, win, pt(f->vertex(0)), pt(f->vertex(1)), pt(f->vertex(2)));
    if (s.maxError >= 0) heap.push({float(s.maxError), f->info(), f, s.u, s.v});
  };
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
    scan(f);

  TileOutput out;
  out.lods.resize(bounds.size());
  auto snapshot = [&](std::size_t level) {
    TileLod& lod = out.lods[level];
    lod.errorBoundM = bounds[level];
    lod.positions.reserve(dt.number_of_vertices());
    lod.indices.reserve(dt.number_of_faces() * 3);
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
      v->info().index = std::uint32_t(lod.positions.size());
      lod.positions.push_back({float(v->point().x()), float(v->point().y()), v->info().z});
    }
    // CGAL's faces are counter-clockwise in (u, v); v runs south, so (0, 2, 1)
    // is counter-clockwise seen from above in local (x, y).
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f)
      for (int i : {0, 2, 1})
        lod.indices.push_back(f->vertex(i)->info().index);
  };

  std::vector<DT::Face_handle> conflicts;
  std::vector<DT::Edge> hole;
  // Levels from coarsest to finest: snapshot as the worst error drops below each bound.
  int level = int(bounds.size()) - 1;
  while (level >= 0) {
    while (!heap.empty() && heap.top().face->info() != heap.top().id)
      heap.pop(); // stale
    const double worst = heap.empty() ? 0.0 : heap.top().error;
    if (worst <= bounds[std::size_t(level)]) {
      snapshot(std::size_t(level--));
      continue;
    }
    const Candidate c = heap.top();
    heap.pop();
    const Point p(c.u, c.v);
    conflicts.clear();
    hole.clear();
    dt.get_conflicts_and_boundary(p, std::back_inserter(conflicts), std::back_inserter(hole),
                                  c.face);
    for (auto f : conflicts)
      f->info() = 0; // their queue entries are stale now
    auto vh = dt.star_hole(p, hole.begin(), hole.end(), conflicts.begin(), conflicts.end());
    vh->info().z = L.at(c.u, c.v);
    auto fc = dt.incident_faces(vh), done = fc;
    do {
      if (!dt.is_infinite(fc)) scan(fc);
    } while (++fc != done);
  }
  // LOD 0 against every sample the tile owns.
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const ScanResult s =
        scanTriangle<true>(L, win, pt(f->vertex(0)), pt(f->vertex(1)), pt(f->vertex(2)));
    out.maxError = std::max(out.maxError, s.maxError);
    out.sumSq += s.sumSq;
    out.samples += s.count;
  }
  return out;
}

} // namespace

std::size_t TerrainMesh::triangles(int lod) const {
  std::size_t n = 0;
  for (const Tile& t : tiles)
    n += t.lods[std::size_t(lod)].triangles();
  return n;
}

std::size_t TerrainMesh::vertices(int lod) const {
  std::size_t n = 0;
  for (const Tile& t : tiles)
    n += t.lods[std::size_t(lod)].positions.size();
  return n;
}

TerrainMesh buildTerrainMesh(const geo::Grid<float>& heights, const MeshSettings& s,
                             const std::vector<ForcedPoint>& forced) {
  const geo::GridSpec& hs = heights.spec();
  if ((s.sea && !(s.sea->spec() == hs)) || (s.lakeIds && !(s.lakeIds->spec() == hs)))
    throw std::logic_error("buildTerrainMesh: water grids differ from the heights'");
  // The lattice: the heights' own grid, or the island's for a window of it.
  const geo::GridSpec& g = s.window ? s.window->island : hs;
  Lattice L{heights,   g.width,         g.height, 0, 0, s.sea, s.sea ? s.seaCeilingM : kNoCeiling,
            s.lakeIds, &s.lakeCeilingsM};
  int uvCol = 0, uvRow = 0, uvW = g.width, uvH = g.height;
  if (s.window) {
    const auto cellsFrom = [&](double a, double b) { return int(std::lround((a - b) / g.cellM)); };
    L.du = cellsFrom(hs.xMinM, g.xMinM), L.dv = cellsFrom(g.yMaxM, hs.yMaxM);
    const geo::GridSpec& uv = s.window->uvGrid;
    uvCol = cellsFrom(uv.xMinM, g.xMinM), uvRow = cellsFrom(g.yMaxM, uv.yMaxM);
    uvW = uv.width, uvH = uv.height;
    if (std::abs(hs.cellM - g.cellM) > 1e-9 * g.cellM ||
        std::abs(uv.cellM - g.cellM) > 1e-9 * g.cellM)
      throw std::logic_error("buildTerrainMesh: a window's cells are not the island's");
  }
  const double U0 = s.pixelIsArea ? -0.5 : 0.0, U1 = s.pixelIsArea ? g.width - 0.5 : g.width - 1.0;
  const double V0 = s.pixelIsArea ? -0.5 : 0.0,
               V1 = s.pixelIsArea ? g.height - 0.5 : g.height - 1.0;
  const double ts = s.tileM / g.cellM;
  TerrainMesh m;
  m.tileM = s.tileM;
  m.cols = std::max(1, int(std::ceil((U1 - U0) / ts - 1e-9)));
  m.rows = std::max(1, int(std::ceil((V1 - V0) / ts - 1e-9)));
  // The tiles meshed: all, or a window's.
  int i0 = 0, i1 = m.cols, j0 = 0, j1 = m.rows;
  if (s.window) {
    const auto& w = *s.window;
    i0 = std::clamp(w.tileCol0, 0, m.cols), i1 = std::clamp(w.tileCol0 + w.tileCols, i0, m.cols);
    j0 = std::clamp(w.tileRow0, 0, m.rows), j1 = std::clamp(w.tileRow0 + w.tileRows, j0, m.rows);
  }
  for (int k = 0; k < std::max(1, s.lods); ++k)
    m.boundsM.push_back(s.errorBoundM * std::pow(2.0, k));
  auto uAt = [&](int i) { return std::min(U1, U0 + i * ts); };
  auto vAt = [&](int j) { return std::min(V1, V0 + j * ts); };
  if (s.window) {
    // Every sample the tiles read (borders' bilinear heights, normals' half
    // cells, the scan) must be in the window: a sample clamped by the window,
    // not by the island, would differ from the island's.
    const int needU0 = std::max(0, int(std::floor(uAt(i0))) - 1),
              needU1 = std::min(g.width - 1, int(std::ceil(uAt(i1))) + 1);
    const int needV0 = std::max(0, int(std::floor(vAt(j0))) - 1),
              needV1 = std::min(g.height - 1, int(std::ceil(vAt(j1))) + 1);
    if (needU0 < L.du || needU1 >= L.du + hs.width || needV0 < L.dv || needV1 >= L.dv + hs.height)
      throw std::logic_error("buildTerrainMesh: the window's heights do not cover its tiles");
  }

  // Forced points in lattice units, with their heights.
  std::vector<Pt> forcedPts;
  for (const ForcedPoint& f : forced)
    forcedPts.push_back({(f.x - g.xMinM) / g.cellM - 0.5, (g.yMaxM - f.y) / g.cellM - 0.5, f.z});

  // Border polylines, simplified once and shared by both tiles beside them.
  auto border = [&](bool vertical, double fixed, double a, double b) {
    std::vector<Pt> pts;
    std::vector<char> keep;
    std::vector<double> ceiling;
    auto add = [&](double t, double z, bool k) {
      pts.push_back(vertical ? Pt{fixed, t, z} : Pt{t, fixed, z});
      keep.push_back(k ? 1 : 0);
      ceiling.push_back(std::max(z, vertical ? L.ceilingNear(fixed, t) : L.ceilingNear(t, fixed)));
    };
    auto h = [&](double t) { return vertical ? L.height(fixed, t) : L.height(t, fixed); };
    std::vector<std::pair<double, double>> extra; // forced points on this border
    for (const Pt& f : forcedPts) {
      const double across = vertical ? f.u : f.v, along = vertical ? f.v : f.u;
      if (std::abs(across - fixed) < 1e-6 && along > a + 1e-6 && along < b - 1e-6)
        extra.emplace_back(along, f.z);
    }
    std::sort(extra.begin(), extra.end());
    std::size_t e = 0;
    add(a, h(a), true);
    for (int t = int(std::floor(a)) + 1; t <= int(std::ceil(b)) - 1; ++t) {
      while (e < extra.size() && extra[e].first < t)
        add(extra[e].first, extra[e].second, true), ++e;
      if (t > a + 1e-9 && t < b - 1e-9) add(t, h(t), false);
    }
    while (e < extra.size())
      add(extra[e].first, extra[e].second, true), ++e;
    add(b, h(b), true);
    std::vector<Pt> out;
    simplify(pts, keep, ceiling, s.errorBoundM, !vertical, out);
    return out;
  };
  // vert[i][j]: the vertical line u = uAt(i) between rows j and j+1; horiz[j][i] likewise.
  // Indexed from the first tile meshed (i0, j0).
  const int nc = i1 - i0, nr = j1 - j0;
  std::vector<std::vector<std::vector<Pt>>> vert(std::size_t(nc) + 1), horiz(std::size_t(nr) + 1);
  tbb::parallel_for(0, nc + 1, [&](int i) {
    for (int j = j0; j < j1; ++j)
      vert[std::size_t(i)].push_back(border(true, uAt(i0 + i), vAt(j), vAt(j + 1)));
  });
  tbb::parallel_for(0, nr + 1, [&](int j) {
    for (int i = i0; i < i1; ++i)
      horiz[std::size_t(j)].push_back(border(false, vAt(j0 + j), uAt(i), uAt(i + 1)));
  });

  std::vector<TileJob> jobs;
  for (int j = 0; j < nr; ++j)
    for (int i = 0; i < nc; ++i) {
      TileJob job{i0 + i, j0 + j, uAt(i0 + i), uAt(i0 + i + 1), vAt(j0 + j), vAt(j0 + j + 1), {}};
      // Corners come with the borders; each border's ends are dropped where
      // another border already brings them.
      for (const Pt& p : horiz[std::size_t(j)][std::size_t(i)])
        job.initial.push_back(p);
      for (const Pt& p : horiz[std::size_t(j) + 1][std::size_t(i)])
        job.initial.push_back(p);
      const auto& left = vert[std::size_t(i)][std::size_t(j)];
      const auto& right = vert[std::size_t(i) + 1][std::size_t(j)];
      for (std::size_t k = 1; k + 1 < left.size(); ++k)
        job.initial.push_back(left[k]);
      for (std::size_t k = 1; k + 1 < right.size(); ++k)
        job.initial.push_back(right[k]);
      for (const Pt& f : forcedPts)
        if (f.u > job.u0 + 1e-6 && f.u < job.u1 - 1e-6 && f.v > job.v0 + 1e-6 &&
            f.v < job.v1 - 1e-6)
          job.initial.push_back(f);
      jobs.push_back(std::move(job));
    }

  std::vector<TileOutput> outputs(jobs.size());
  tbb::parallel_for(
      std::size_t(0), jobs.size(),
      [&](std::size_t t) { outputs[t] = meshTile(L, jobs[t], m.boundsM); },
      tbb::simple_partitioner());

  double sumSq = 0;
  std::size_t samples = 0;
  for (std::size_t t = 0; t < jobs.size(); ++t) {
    Tile tile;
    tile.col = jobs[t].col;
    tile.row = jobs[t].row;
    tile.x0 = g.xMinM + (jobs[t].u0 + 0.5) * g.cellM;
    tile.x1 = g.xMinM + (jobs[t].u1 + 0.5) * g.cellM;
    tile.y1 = g.yMaxM - (jobs[t].v0 + 0.5) * g.cellM;
    tile.y0 = g.yMaxM - (jobs[t].v1 + 0.5) * g.cellM;
    tile.lods = std::move(outputs[t].lods);
    // Lattice units to local metres; normals from the DEM gradient (smooth and
    // identical on both sides of a tile border); UVs over the whole grid.
    for (TileLod& lod : tile.lods) {
      lod.normals.resize(lod.positions.size());
      lod.uvs.resize(lod.positions.size());
      for (std::size_t i = 0; i < lod.positions.size(); ++i) {
        auto& p = lod.positions[i];
        const double u = p[0], v = p[1];
        const double dzdu = (L.height(u + 0.5, v) - L.height(u - 0.5, v)) / g.cellM;
        const double dzdv = (L.height(u, v + 0.5) - L.height(u, v - 0.5)) / g.cellM; // v runs south
        const double nx = -dzdu, ny = dzdv, nz = 1.0, len = std::sqrt(nx * nx + ny * ny + nz * nz);
        lod.normals[i] = {float(nx / len), float(ny / len), float(nz / len)};
        lod.uvs[i] = {float((u + 0.5 - uvCol) / uvW), float((v + 0.5 - uvRow) / uvH)};
        p = {float(g.xMinM + (u + 0.5) * g.cellM), float(g.yMaxM - (v + 0.5) * g.cellM), p[2]};
      }
    }
    m.maxErrorM = std::max(m.maxErrorM, outputs[t].maxError);
    sumSq += outputs[t].sumSq;
    samples += outputs[t].samples;
    m.tiles.push_back(std::move(tile));
  }
  m.rmsErrorM = samples ? std::sqrt(sumSq / double(samples)) : 0.0;
  return m;
}

} // namespace macchia::mesh
