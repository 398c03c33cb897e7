#include "town/footprints.hpp"

#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "town/record_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sys/stat.h>

namespace macchia::town {

namespace {
constexpr char kMagic[8] = {'M', 'A', 'C', 'F', 'O', 'O', 'T', 'P'};
constexpr std::uint32_t kVersion = 1;
// Per footprint: id, 8 flag bytes, 8 colour bytes, 4 heights, the ring count.
constexpr std::size_t kFixed = 8 + 8 + 8 + 16 + 4;
// Beyond these a footprint is damage, not a building.
constexpr std::uint32_t kMaxRings = 100'000, kMaxPoints = 1'000'000, kMaxVertices = 8'000'000;

bool finite(float v) {
  return std::isfinite(v);
}
} // namespace

const char* roofShapeName(RoofShape r) {
  switch (r) {
  case RoofShape::Hipped:
    return "hipped";
  case RoofShape::Gabled:
    return "gabled";
  case RoofShape::Flat:
    break;
  }
  return "flat";
}

double ringAreaM2(const Ring2& r) {
  double a = 0;
  for (std::size_t i = 0, n = r.size(); i < n; ++i) {
    const auto& p = r[i];
    const auto& q = r[(i + 1) % n];
    a += double(p[0]) * q[1] - double(q[0]) * p[1];
  }
  return 0.5 * a;
}

double Footprint::areaM2() const {
  double a = 0;
  for (std::size_t k = 0; k < rings.size(); ++k)
    a += k == 0 ? std::abs(ringAreaM2(rings[k])) : -std::abs(ringAreaM2(rings[k]));
  return std::max(0.0, a);
}

std::array<float, 4> Footprint::bounds() const {
  std::array<float, 4> b{1e30f, 1e30f, -1e30f, -1e30f};
  if (rings.empty()) return {0, 0, 0, 0};
  for (const auto& p : rings[0])
    b = {std::min(b[0], p[0]), std::min(b[1], p[1]), std::max(b[2], p[0]), std::max(b[3], p[1])};
  return b;
}

bool footprintNear(const Footprint& f, double x, double y, double marginM) {
  bool inside = false;
  double nearest2 = 1e300;
  for (const Ring2& r : f.rings)
    for (std::size_t i = 0, n = r.size(), j = n - 1; i < n; j = i++) {
      const double xi = r[i][0], yi = r[i][1], xj = r[j][0], yj = r[j][1];
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) inside = !inside;
      if (marginM > 0) {
        const double dx = xj - xi, dy = yj - yi, l2 = dx * dx + dy * dy;
        const double t = l2 > 0 ? std::clamp(((x - xi) * dx + (y - yi) * dy) / l2, 0.0, 1.0) : 0.0;
        const double ex = xi + t * dx - x, ey = yi + t * dy - y;
        nearest2 = std::min(nearest2, ex * ex + ey * ey);
      }
    }
  return inside || nearest2 <= marginM * marginM;
}

void writeFootprintsFile(const std::string& path, const std::vector<Footprint>& footprints) {
  std::string out = recordHeader(kMagic, kVersion, std::uint64_t(footprints.size()));
  for (const Footprint& f : footprints) {
    put(out, f.osmId);
    const std::uint8_t flags = std::uint8_t(f.heightTagged | f.levelsTagged << 1 |
                                            f.roofTagged << 2 | f.colourTagged << 3 | f.pool << 4);
    for (std::uint8_t v : {std::uint8_t(f.relation), std::uint8_t(f.part), std::uint8_t(f.drawn),
                           std::uint8_t(f.roof), f.storeys, f.storeyDm, flags, std::uint8_t(0)})
      put(out, v);
    for (std::uint8_t v : f.wall)
      put(out, v);
    for (std::uint8_t v : f.roofColour)
      put(out, v);
    put(out, std::uint16_t(0));
    for (float v : {f.baseM, f.bottomM, f.eavesM, f.topM})
      put(out, v);
    put(out, std::uint32_t(f.rings.size()));
    for (const Ring2& r : f.rings)
      put(out, std::uint32_t(r.size()));
    for (const Ring2& r : f.rings)
      out.append(reinterpret_cast<const char*>(r.data()), r.size() * sizeof(r[0]));
    put(out, std::uint32_t(f.vertices.size()));
    put(out, std::uint32_t(f.indices.size()));
    out.append(reinterpret_cast<const char*>(f.vertices.data()),
               f.vertices.size() * sizeof(FootprintVertex));
    out.append(reinterpret_cast<const char*>(f.indices.data()),
               f.indices.size() * sizeof(std::uint32_t));
  }
  io::writeFileAtomic(path, out);
}

std::vector<Footprint> readFootprintsFile(const std::string& path) {
  const std::string bytes = readRecordFile(path, kMagic, "footprints");
  Cursor c(path, bytes);
  const auto n = readRecordHeader(c, path, kVersion, bytes.size(), kFixed, "footprints");
  std::vector<Footprint> out(n);
  auto bad = [&](std::size_t i, const std::string& what) {
    return InputError(path + ": footprint " + std::to_string(i) + ": " + what);
  };
  for (std::size_t i = 0; i < n; ++i) {
    Footprint& f = out[i];
    f.osmId = c.get<std::int64_t>();
    std::uint8_t b[8];
    c.array(b, 8);
    if (b[0] > 1 || b[1] > 1 || b[2] > 1 || b[3] > 2 || b[6] > 31)
      throw bad(i, "flags out of range");
    f.relation = b[0], f.part = b[1], f.drawn = b[2], f.roof = RoofShape(b[3]);
    f.storeys = b[4], f.storeyDm = b[5];
    f.heightTagged = b[6] & 1, f.levelsTagged = b[6] & 2, f.roofTagged = b[6] & 4,
    f.colourTagged = b[6] & 8, f.pool = b[6] & 16;
    if (f.storeyDm < 20 || f.storeyDm > 60) throw bad(i, "a storey height out of 2..6 m");
    c.array(f.wall.data(), 3);
    c.array(f.roofColour.data(), 3);
    c.get<std::uint16_t>();
    f.baseM = c.get<float>(), f.bottomM = c.get<float>(), f.eavesM = c.get<float>(),
    f.topM = c.get<float>();
    if (!finite(f.baseM) || !finite(f.bottomM) || !finite(f.eavesM) || !finite(f.topM) ||
        !(f.baseM <= f.bottomM && f.bottomM < f.eavesM && f.eavesM <= f.topM) ||
        f.topM - f.baseM > 1000 || std::abs(f.baseM) > 12000)
      throw bad(i, "heights out of order or range (base <= bottom < eaves <= top, under 1 km)");
    const auto rings = c.get<std::uint32_t>();
    if (rings == 0 || rings > kMaxRings) throw bad(i, "ring count out of 1..100000");
    c.need(std::size_t(rings) * 4);
    std::vector<std::uint32_t> sizes(rings);
    c.array(sizes.data(), rings);
    std::uint64_t points = 0;
    for (std::uint32_t s : sizes) {
      if (s < 3) throw bad(i, "a ring of fewer than 3 points");
      points += s;
    }
    if (points > kMaxPoints) throw bad(i, "more than 1000000 ring points");
    c.need(points * 8);
    f.rings.resize(rings);
    for (std::uint32_t k = 0; k < rings; ++k) {
      f.rings[k].resize(sizes[k]);
      c.array(f.rings[k].data(), sizes[k]);
      for (const auto& p : f.rings[k])
        if (!finite(p[0]) || !finite(p[1]) || std::abs(p[0]) > 1e7f || std::abs(p[1]) > 1e7f)
          throw bad(i, "a ring point not finite or beyond 10000 km");
    }
    const auto nv = c.get<std::uint32_t>(), ni = c.get<std::uint32_t>();
    if (nv > kMaxVertices || ni > 3 * std::uint64_t(kMaxVertices) || ni % 3 != 0)
      throw bad(i, "a mesh's sizes out of range");
    c.need(std::size_t(nv) * sizeof(FootprintVertex) + std::size_t(ni) * 4);
    f.vertices.resize(nv);
    c.array(f.vertices.data(), nv);
    f.indices.resize(ni);
    c.array(f.indices.data(), ni);
    for (const FootprintVertex& v : f.vertices)
      if (!finite(v.x) || !finite(v.y) || !finite(v.z) || !finite(v.nx) || !finite(v.ny) ||
          !finite(v.nz) || !finite(v.along) || std::uint8_t(v.kind) > 3)
        throw bad(i, "a mesh vertex not finite or of no known kind");
    for (std::uint32_t k : f.indices)
      if (k >= nv) throw bad(i, "a triangle index past its vertices");
  }
  if (!c.done()) throw InputError(path + ": bytes after its last footprint");
  return out;
}

} // namespace macchia::town
