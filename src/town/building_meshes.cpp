#include "town/building_meshes.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::town {

namespace {
using V = std::array<float, 3>;
V sub(const V& a, const V& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
V cross(const V& a, const V& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
float dot(const V& a, const V& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// A planar convex face, turned to face away from `inside`, fanned into triangles.
void face(UnitMesh& m, std::vector<V> pts, const V& inside) {
  V n = cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]));
  V centre{0, 0, 0};
  for (const V& p : pts)
    for (int k = 0; k < 3; ++k)
      centre[std::size_t(k)] += p[std::size_t(k)] / float(pts.size());
  if (dot(n, sub(centre, inside)) < 0) {
    std::reverse(pts.begin(), pts.end());
    n = {-n[0], -n[1], -n[2]};
  }
  const float l = std::sqrt(dot(n, n));
  for (float& k : n)
    k /= l;
  const auto base = std::uint32_t(m.positions.size());
  for (const V& p : pts)
    m.positions.push_back(p), m.normals.push_back(n);
  for (std::uint32_t k = 1; k + 1 < pts.size(); ++k)
    m.indices.insert(m.indices.end(), {base, base + k, base + k + 1});
}
} // namespace

UnitMesh unitBox() {
  UnitMesh m;
  const V in{0, 0, 0.5f};
  const float a = 0.5f;
  face(m, {{-a, -a, 1}, {a, -a, 1}, {a, a, 1}, {-a, a, 1}}, in);
  face(m, {{-a, -a, 0}, {a, -a, 0}, {a, a, 0}, {-a, a, 0}}, in);
  face(m, {{a, -a, 0}, {a, a, 0}, {a, a, 1}, {a, -a, 1}}, in);
  face(m, {{-a, -a, 0}, {-a, a, 0}, {-a, a, 1}, {-a, -a, 1}}, in);
  face(m, {{-a, a, 0}, {a, a, 0}, {a, a, 1}, {-a, a, 1}}, in);
  face(m, {{-a, -a, 0}, {a, -a, 0}, {a, -a, 1}, {-a, -a, 1}}, in);
  return m;
}

UnitMesh unitHipRoof() {
  UnitMesh m;
  const V in{0, 0, 0.3f}, e0{-0.5f, -0.5f, 0}, e1{0.5f, -0.5f, 0}, e2{0.5f, 0.5f, 0},
      e3{-0.5f, 0.5f, 0}, r0{-0.25f, 0, 1}, r1{0.25f, 0, 1};
  face(m, {e0, e1, r1, r0}, in);
  face(m, {e2, e3, r0, r1}, in);
  face(m, {e1, e2, r1}, in);
  face(m, {e3, e0, r0}, in);
  return m;
}

} // namespace macchia::town
