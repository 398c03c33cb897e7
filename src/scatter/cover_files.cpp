#include "scatter/cover_files.hpp"

#include "geo/error.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <sys/stat.h>
#include <unistd.h>

namespace macchia::scatter {

namespace {
template <class T> void put(std::string& f, const T& v) {
  f.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

// Header and index in memory, then the records straight from their vectors.
template <class Record>
void writeRegionFile(const std::string& path, const char magic[8], std::uint32_t version,
                     const RegionGrid& g, const std::vector<std::vector<Record>>& perRegion,
                     const std::vector<std::string>& names) {
  if (perRegion.size() != std::size_t(g.count()))
    throw std::invalid_argument("writeRegionFile: one record list per region expected");
  std::string head(magic, 8);
  put(head, version);
  put(head, std::uint32_t(sizeof(Record)));
  put(head, g.x0(0)); // a window's own first region (the island's corner on the island)
  put(head, g.y1(0));
  put(head, g.regionM);
  put(head, std::int32_t(g.cols));
  put(head, std::int32_t(g.rows));
  put(head, std::uint32_t(names.size()));
  for (const auto& n : names) {
    put(head, std::uint16_t(n.size()));
    head += n;
  }
  for (const auto& r : perRegion) {
    if (r.size() > UINT32_MAX)
      throw OutputError("output: cannot write " + path + " (a region holds " +
                        std::to_string(r.size()) + " records; at most 4294967295)");
    put(head, std::uint32_t(r.size()));
  }
  std::ofstream f(path, std::ios::binary);
  f.write(head.data(), std::streamsize(head.size()));
  for (const auto& r : perRegion)
    f.write(reinterpret_cast<const char*>(r.data()), std::streamsize(r.size() * sizeof(Record)));
  f.close(); // a full disk often shows only when the last buffer is flushed
  if (!f) throw OutputError("output: cannot write " + path + " (" + std::strerror(errno) + ")");
}

constexpr char kGrassMagic[8] = {'M', 'A', 'C', 'G', 'R', 'A', 'S', 'S'};
constexpr char kPlantMagic[8] = {'M', 'A', 'C', 'P', 'L', 'A', 'N', 'T'};
// Version 3 / 2: the index holds counts only (4 bytes a region, was 12).
constexpr std::uint32_t kGrassVersion = 3, kPlantVersion = 2;
} // namespace

void writeGrassFile(const std::string& path, const GrassField& g,
                    const std::vector<std::string>& names) {
  std::vector<std::string> grassNames;
  for (int s : g.species)
    grassNames.push_back(names.at(std::size_t(s)));
  writeRegionFile(path, kGrassMagic, kGrassVersion, g.regions, g.perRegion, grassNames);
}

void writePlantsFile(const std::string& path, const RegionGrid& regions,
                     const std::vector<std::vector<PlantInstance>>& perRegion,
                     const std::vector<std::string>& names) {
  writeRegionFile(path, kPlantMagic, kPlantVersion, regions, perRegion, names);
}

RegionFile::RegionFile(const std::string& path, const char magic[8], std::uint32_t version,
                       std::uint32_t recordBytes)
    : path_(path)
    , recordBytes_(recordBytes) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw InputError(path + ": not a regular file");
  }
  const auto size = std::uint64_t(st.st_size);
  std::uint64_t at = 0;
  auto bytes = [&](void* dst, std::size_t n) {
    if (at + n > size || ::pread(fd_, dst, n, off_t(at)) != ssize_t(n)) {
      ::close(fd_);
      fd_ = -1;
      throw InputError(path + ": truncated (the header or index ends past the file)");
    }
    at += n;
  };
  auto get = [&]<class T>(T) {
    T v;
    bytes(&v, sizeof v);
    return v;
  };
  auto fail = [&](const std::string& what) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(path + ": " + what);
  };
  char m[8];
  bytes(m, 8);
  if (std::memcmp(m, magic, 8) != 0)
    fail("not a Macchia " + std::string(magic, 8) + " file (wrong magic)");
  if (get(std::uint32_t()) != version)
    fail("unsupported version (expected " + std::to_string(version) + "; rebuild the bundle)");
  if (get(std::uint32_t()) != recordBytes)
    fail("records of the wrong size (expected " + std::to_string(recordBytes) + " bytes)");
  regions_.xMinM = get(double());
  regions_.yMaxM = get(double());
  regions_.regionM = get(double());
  regions_.cols = get(std::int32_t());
  regions_.rows = get(std::int32_t());
  regions_.islandCols = regions_.cols;
  regions_.islandRows = regions_.rows;
  regions_.widthM = regions_.cols * regions_.regionM;
  regions_.heightM = regions_.rows * regions_.regionM;
  if (!std::isfinite(regions_.xMinM) || !std::isfinite(regions_.yMaxM) ||
      !(regions_.regionM >= 1 && regions_.regionM <= 1e5))
    fail("bad region grid origin or size");
  if (regions_.cols <= 0 || regions_.rows <= 0 ||
      std::uint64_t(regions_.cols) * std::uint64_t(regions_.rows) * 4 > size)
    fail("bad region grid (" + std::to_string(regions_.cols) + " x " +
         std::to_string(regions_.rows) + " regions do not fit in the file)");
  const auto n = get(std::uint32_t());
  if (n > 4096) fail("too many species names (" + std::to_string(n) + ")");
  for (std::uint32_t i = 0; i < n; ++i) {
    std::string s(get(std::uint16_t()), '\0');
    bytes(s.data(), s.size());
    names_.push_back(std::move(s));
  }
  const std::size_t k = std::size_t(regions_.count());
  first_.resize(k);
  count_.resize(k);
  bytes(count_.data(), k * 4);
  dataStart_ = at;
  // Regions follow each other: each starts where the one before it ends.
  const std::uint64_t most = (size - std::min(size, dataStart_)) / recordBytes_;
  for (std::size_t i = 0; i < k; ++i) {
    first_[i] = total_;
    total_ += count_[i];
    if (total_ > most) break; // the size check below names it; no overflow on the way
  }
  if (dataStart_ + total_ * recordBytes_ != size)
    fail("holds " + std::to_string(size - std::min(size, dataStart_)) +
         " bytes of records; its index says " + std::to_string(total_) + " x " +
         std::to_string(recordBytes_));
}

RegionFile::~RegionFile() {
  if (fd_ >= 0) ::close(fd_);
}

std::size_t RegionFile::count(int region) const {
  return region >= 0 && std::size_t(region) < count_.size() ? count_[std::size_t(region)] : 0;
}

void RegionFile::read(int region, void* out) const {
  const std::size_t n = count(region) * recordBytes_;
  if (!n) return;
  auto* dst = static_cast<char*>(out);
  std::uint64_t at = dataStart_ + first_[std::size_t(region)] * recordBytes_;
  for (std::size_t done = 0; done < n;) {
    const ssize_t got = ::pread(fd_, dst + done, n - done, off_t(at + done));
    if (got <= 0)
      throw InputError(path_ + ": cannot read region " + std::to_string(region) + " (" +
                       (got < 0 ? std::strerror(errno) : "file shrank") + ")");
    done += std::size_t(got);
  }
}

std::unique_ptr<RegionFile> openGrassFile(const std::string& path) {
  return std::make_unique<RegionFile>(path, kGrassMagic, kGrassVersion,
                                      std::uint32_t(sizeof(GrassInstance)));
}

std::unique_ptr<RegionFile> openPlantsFile(const std::string& path) {
  return std::make_unique<RegionFile>(path, kPlantMagic, kPlantVersion,
                                      std::uint32_t(sizeof(PlantInstance)));
}

std::vector<GrassInstance> readGrassRegion(const RegionFile& f, int region) {
  std::vector<GrassInstance> out(f.count(region));
  f.read(region, out.data());
  return out;
}

std::vector<PlantInstance> readPlantsRegion(const RegionFile& f, int region) {
  std::vector<PlantInstance> out(f.count(region));
  f.read(region, out.data());
  return out;
}

GrassField readGrassFile(const std::string& path, std::vector<std::string>* names) {
  const auto f = openGrassFile(path);
  GrassField g;
  g.regions = f->regions();
  if (names) *names = f->names();
  if (f->names().size() > 16) throw InputError(path + ": more than 16 grass species");
  for (std::size_t i = 0; i < f->names().size(); ++i)
    g.species.push_back(int(i));
  g.perRegion.resize(std::size_t(g.regions.count()));
  for (int r = 0; r < g.regions.count(); ++r)
    g.perRegion[std::size_t(r)] = readGrassRegion(*f, r);
  return g;
}

PlacedPlant placed(const RegionGrid& g, int region, const PlantInstance& p) {
  const double step = g.regionM / 65536.0;
  PlacedPlant out;
  out.x = g.x0(region % g.cols) + (p.u + 0.5) * step;
  out.y = g.y1(region / g.cols) - (p.v + 0.5) * step;
  out.z = p.z;
  out.heightM = p.heightCm / 100.0;
  out.radiusM = p.radiusCm / 100.0;
  out.rotationDeg = p.rotation * 360.0 / 256.0;
  out.species = p.species;
  out.age = p.age;
  return out;
}

PlantInstance plantInstance(const RegionGrid& g, int region, const Plant& p, double z,
                            double heightM, double crownM) {
  const double step = 65536.0 / g.regionM;
  PlantInstance out;
  out.u = std::uint16_t(std::clamp((p.x - g.x0(region % g.cols)) * step, 0.0, 65535.0));
  out.v = std::uint16_t(std::clamp((g.y1(region / g.cols) - p.y) * step, 0.0, 65535.0));
  out.z = float(z);
  out.species = p.species;
  out.rotation = p.rotation;
  out.age = p.age;
  out.heightCm = std::uint16_t(std::clamp(std::lround(heightM * 100.0), 0l, 65535l));
  out.radiusCm = std::uint16_t(std::clamp(std::lround(crownM * 100.0), 0l, 65535l));
  return out;
}

std::vector<PlantRow> readPlantsCsv(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("plants: cannot open " + path);
  // The whole file at once, split in place: a bundle holds millions of rows.
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  std::vector<PlantRow> rows;
  std::size_t at = text.find('\n'); // after the header
  std::size_t lineNo = 1;
  std::array<std::string_view, 14> c;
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
      throw InputError(path + ":" + std::to_string(lineNo) + ": expected 14 columns, got " +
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
    r.radiusM = number(11), r.heightM = number(12), r.crownM = number(13);
    rows.push_back(std::move(r));
  }
  return rows;
}

} // namespace macchia::scatter
