#include "scatter/cover_files.hpp"

#include "geo/error.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

namespace macchia::scatter {

namespace {
template <class T> void put(std::ofstream& f, const T& v) {
  f.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T> T get(std::ifstream& f, const std::string& path) {
  T v;
  if (!f.read(reinterpret_cast<char*>(&v), sizeof(T)))
    throw InputError(path + ": truncated grass file");
  return v;
}
} // namespace

void writeGrassFile(const std::string& path, const GrassField& g,
                    const std::vector<std::string>& names) {
  std::ofstream f(path, std::ios::binary);
  f.write("MACGRASS", 8);
  put(f, std::uint32_t(1));
  put(f, g.regions.xMinM);
  put(f, g.regions.yMaxM);
  put(f, g.regions.regionM);
  put(f, std::int32_t(g.regions.cols));
  put(f, std::int32_t(g.regions.rows));
  put(f, std::uint32_t(names.size()));
  for (const auto& n : names) {
    put(f, std::uint16_t(n.size()));
    f.write(n.data(), std::streamsize(n.size()));
  }
  std::uint64_t offset = 0;
  for (const auto& r : g.perRegion) {
    put(f, offset);
    put(f, std::uint32_t(r.size()));
    offset += r.size();
  }
  static_assert(sizeof(GrassInstance) == 8);
  for (const auto& r : g.perRegion)
    f.write(reinterpret_cast<const char*>(r.data()),
            std::streamsize(r.size() * sizeof(GrassInstance)));
  f.close(); // a full disk often shows only when the last buffer is flushed
  if (!f) throw OutputError("output: cannot write " + path + " (" + std::strerror(errno) + ")");
}

GrassField readGrassFile(const std::string& path, std::vector<std::string>* names) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("grass: cannot open " + path);
  char magic[8];
  if (!f.read(magic, 8) || std::memcmp(magic, "MACGRASS", 8) != 0)
    throw InputError(path + ": not a Macchia grass file");
  if (get<std::uint32_t>(f, path) != 1) throw InputError(path + ": unsupported grass file version");
  GrassField g;
  g.regions.xMinM = get<double>(f, path);
  g.regions.yMaxM = get<double>(f, path);
  g.regions.regionM = get<double>(f, path);
  g.regions.cols = get<std::int32_t>(f, path);
  g.regions.rows = get<std::int32_t>(f, path);
  if (g.regions.cols <= 0 || g.regions.rows <= 0 || g.regions.count() > 100'000'000)
    throw InputError(path + ": bad region grid");
  const auto n = get<std::uint32_t>(f, path);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::string s(get<std::uint16_t>(f, path), '\0');
    f.read(s.data(), std::streamsize(s.size()));
    if (names) names->push_back(std::move(s));
  }
  std::vector<std::uint32_t> counts(static_cast<std::size_t>(g.regions.count()));
  for (auto& c : counts) {
    get<std::uint64_t>(f, path);
    c = get<std::uint32_t>(f, path);
  }
  g.perRegion.resize(counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    g.perRegion[i].resize(counts[i]);
    if (!f.read(reinterpret_cast<char*>(g.perRegion[i].data()),
                std::streamsize(counts[i] * sizeof(GrassInstance))))
      throw InputError(path + ": truncated grass file");
  }
  return g;
}

std::vector<PlantRow> readPlantsCsv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("plants: cannot open " + path);
  // The whole file at once, split in place: a bundle holds millions of rows.
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<PlantRow> rows;
  std::size_t at = text.find('\n'); // after the header
  std::size_t lineNo = 1;
  std::array<std::string_view, 13> c;
  while (at != std::string::npos && at + 1 < text.size()) {
    const std::size_t start = at + 1;
    at = text.find('\n', start);
    const std::string_view line(text.data() + start,
                                (at == std::string::npos ? text.size() : at) - start);
    ++lineNo;
    if (line.empty()) continue;
    std::size_t n = 0, from = 0;
    while (n < c.size()) {
      const std::size_t comma = line.find(',', from);
      c[n++] = line.substr(from, comma == std::string_view::npos ? comma : comma - from);
      if (comma == std::string_view::npos) break;
      from = comma + 1;
    }
    if (n < c.size())
      throw InputError(path + ":" + std::to_string(lineNo) + ": expected 13 columns, got " +
                       std::to_string(n));
    auto number = [&](int k) {
      double v = 0;
      const auto* b = c[std::size_t(k)].data();
      const auto* e = b + c[std::size_t(k)].size();
      const auto r = std::from_chars(b, e, v);
      if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
        throw InputError(path + ":" + std::to_string(lineNo) + ": column " + std::to_string(k + 1) +
                         ": expected a number, got \"" + std::string(c[std::size_t(k)]) + "\"");
      return v;
    };
    PlantRow r;
    r.species = std::string(c[0]);
    r.x = number(2), r.y = number(3), r.z = number(4);
    r.rotationDeg = number(8), r.scale = number(9), r.age = int(number(10));
    r.radiusM = number(11), r.heightM = number(12);
    rows.push_back(std::move(r));
  }
  return rows;
}

} // namespace macchia::scatter
