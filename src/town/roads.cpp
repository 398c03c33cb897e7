#include "town/roads.hpp"

#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "town/record_io.hpp"

#include <algorithm>
#include <cmath>

namespace macchia::town {

namespace {
constexpr char kMagic[8] = {'M', 'A', 'C', 'R', 'O', 'A', 'D', 'S'};
constexpr std::uint32_t kVersion = 1;
// Per road: id, 4 flag bytes, width, the class name's length, 3 counts.
constexpr std::size_t kFixed = 8 + 4 + 4 + 4 + 12;
constexpr std::uint32_t kMaxPoints = 1'000'000, kMaxVertices = 8'000'000;
} // namespace

const char* surfaceName(Surface s) {
  switch (s) {
  case Surface::PavingStones:
    return "paving_stones";
  case Surface::Gravel:
    return "gravel";
  case Surface::Dirt:
    return "dirt";
  case Surface::Asphalt:
    break;
  }
  return "asphalt";
}

std::array<std::uint8_t, 3> surfaceColour(Surface s) {
  switch (s) {
  case Surface::PavingStones:
    return {150, 140, 128};
  case Surface::Gravel:
    return {176, 168, 150};
  case Surface::Dirt:
    return {140, 112, 84};
  case Surface::Asphalt:
    break;
  }
  return {86, 86, 90};
}

double Road::lengthM() const {
  double l = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i)
    l += std::hypot(double(line[i + 1][0]) - line[i][0], double(line[i + 1][1]) - line[i][1]);
  return l;
}

double distanceToLine(const Road& r, double x, double y) {
  double best = 1e300;
  for (std::size_t i = 0; i + 1 < r.line.size(); ++i) {
    const double ax = r.line[i][0], ay = r.line[i][1], dx = r.line[i + 1][0] - ax,
                 dy = r.line[i + 1][1] - ay, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(ax + t * dx - x, ay + t * dy - y));
  }
  return best;
}

void writeRoadsFile(const std::string& path, const std::vector<Road>& roads) {
  std::string out = recordHeader(kMagic, kVersion, std::uint64_t(roads.size()));
  for (const Road& r : roads) {
    put(out, r.osmId);
    for (std::uint8_t v :
         {std::uint8_t(r.surface), std::uint8_t(r.bridge), std::uint8_t(0), std::uint8_t(0)})
      put(out, v);
    put(out, r.widthM);
    put(out, std::uint32_t(r.highway.size()));
    put(out, std::uint32_t(r.line.size()));
    put(out, std::uint32_t(r.vertices.size()));
    put(out, std::uint32_t(r.indices.size()));
    out += r.highway;
    out.append(reinterpret_cast<const char*>(r.line.data()), r.line.size() * sizeof(r.line[0]));
    out.append(reinterpret_cast<const char*>(r.vertices.data()),
               r.vertices.size() * sizeof(RoadVertex));
    out.append(reinterpret_cast<const char*>(r.indices.data()), r.indices.size() * 4);
  }
  io::writeFileAtomic(path, out);
}

std::vector<Road> readRoadsFile(const std::string& path) {
  const std::string bytes = readRecordFile(path, kMagic, "roads");
  Cursor c(path, bytes);
  const auto n = readRecordHeader(c, path, kVersion, bytes.size(), kFixed, "roads");
  std::vector<Road> out(n);
  auto bad = [&](std::size_t i, const std::string& what) {
    return InputError(path + ": road " + std::to_string(i) + ": " + what);
  };
  for (std::size_t i = 0; i < n; ++i) {
    Road& r = out[i];
    r.osmId = c.get<std::int64_t>();
    std::uint8_t f[4];
    c.array(f, 4);
    if (f[0] > 3 || f[1] > 1) throw bad(i, "flags out of range");
    r.surface = Surface(f[0]), r.bridge = f[1];
    r.widthM = c.get<float>();
    if (!std::isfinite(r.widthM) || r.widthM <= 0 || r.widthM > 100)
      throw bad(i, "a width out of 0..100 m");
    const auto name = c.get<std::uint32_t>(), points = c.get<std::uint32_t>(),
               nv = c.get<std::uint32_t>(), ni = c.get<std::uint32_t>();
    if (name > 64 || points < 2 || points > kMaxPoints || nv > kMaxVertices ||
        ni > 3 * std::uint64_t(kMaxVertices) || ni % 3 != 0)
      throw bad(i, "sizes out of range");
    c.need(name + std::size_t(points) * 8 + std::size_t(nv) * sizeof(RoadVertex) +
           std::size_t(ni) * 4);
    r.highway.resize(name);
    c.array(r.highway.data(), name);
    r.line.resize(points);
    c.array(r.line.data(), points);
    for (const auto& p : r.line)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || std::abs(p[0]) > 1e7f ||
          std::abs(p[1]) > 1e7f)
        throw bad(i, "a point not finite or beyond 10000 km");
    r.vertices.resize(nv);
    c.array(r.vertices.data(), nv);
    r.indices.resize(ni);
    c.array(r.indices.data(), ni);
    for (const RoadVertex& v : r.vertices)
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) ||
          !std::isfinite(v.nx) || !std::isfinite(v.ny) || !std::isfinite(v.nz) ||
          !std::isfinite(v.along) || !std::isfinite(v.across))
        throw bad(i, "a mesh vertex not finite");
    for (std::uint32_t k : r.indices)
      if (k >= nv) throw bad(i, "a triangle index past its vertices");
  }
  if (!c.done()) throw InputError(path + ": bytes after its last road");
  return out;
}

} // namespace macchia::town
