#include "town/buildings.hpp"

#include "geo/error.hpp"
#include "io/output_bundle.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sys/stat.h>

namespace macchia::town {

namespace {
constexpr char kMagic[8] = {'M', 'A', 'C', 'B', 'U', 'I', 'L', 'D'};
constexpr std::uint32_t kVersion = 1, kRecord = sizeof(Building);
constexpr std::size_t kHeader = 8 + 4 + 4 + 8;
} // namespace

std::array<std::array<double, 2>, 4> Building::corners() const {
  const double c = std::cos(headingRad), s = std::sin(headingRad);
  const double hw = 0.5 * widthM, hd = 0.5 * depthM;
  std::array<std::array<double, 2>, 4> out;
  const double u[4] = {-hw, -hw, hw, hw}, v[4] = {hd, -hd, -hd, hd};
  for (int k = 0; k < 4; ++k)
    out[std::size_t(k)] = {x + c * u[k] - s * v[k], y + s * u[k] + c * v[k]};
  return out;
}

bool Building::near(double px, double py, double marginM) const {
  const double c = std::cos(headingRad), s = std::sin(headingRad);
  const double dx = px - x, dy = py - y;
  const double u = std::abs(c * dx + s * dy) - 0.5 * widthM,
               v = std::abs(-s * dx + c * dy) - 0.5 * depthM;
  const double outU = std::max(0.0, u), outV = std::max(0.0, v);
  return outU * outU + outV * outV <= marginM * marginM;
}

double Building::ridgeM() const {
  // A hip roof pitched at about 22°, over the shorter side.
  return roof == Roof::Tiled ? 0.2 * std::min(widthM, depthM) : 0.0;
}

void writeBuildingsFile(const std::string& path, const std::vector<Building>& buildings) {
  std::string out(kHeader + buildings.size() * kRecord, '\0');
  char* p = out.data();
  std::memcpy(p, kMagic, 8);
  std::memcpy(p + 8, &kVersion, 4);
  std::memcpy(p + 12, &kRecord, 4);
  const std::uint64_t n = buildings.size();
  std::memcpy(p + 16, &n, 8);
  if (n > 0) std::memcpy(p + kHeader, buildings.data(), buildings.size() * kRecord);
  io::writeFileAtomic(path, out);
}

std::vector<Building> readBuildingsFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(path + ": not a regular file");
  if (std::uint64_t(st.st_size) < kHeader)
    throw InputError(path + ": truncated (shorter than its header)");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open");
  char h[kHeader];
  f.read(h, kHeader);
  if (!f || std::memcmp(h, kMagic, 8) != 0)
    throw InputError(path + ": not a Macchia buildings file (wrong magic)");
  std::uint32_t version = 0, record = 0;
  std::uint64_t n = 0;
  std::memcpy(&version, h + 8, 4);
  std::memcpy(&record, h + 12, 4);
  std::memcpy(&n, h + 16, 8);
  if (version != kVersion)
    throw InputError(path + ": version " + std::to_string(version) + ", expected " +
                     std::to_string(kVersion));
  if (record != kRecord)
    throw InputError(path + ": records of " + std::to_string(record) + " bytes, expected " +
                     std::to_string(kRecord));
  if (n > (std::uint64_t(st.st_size) - kHeader) / kRecord ||
      kHeader + n * kRecord != std::uint64_t(st.st_size))
    throw InputError(path + ": says " + std::to_string(n) + " buildings, but holds " +
                     std::to_string((std::uint64_t(st.st_size) - kHeader) / kRecord));
  std::vector<Building> out(n);
  if (n > 0) f.read(reinterpret_cast<char*>(out.data()), std::streamsize(n * kRecord));
  if (!f) throw InputError(path + ": truncated");
  for (const Building& b : out) {
    const bool ok = std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.headingRad) &&
                    std::isfinite(b.baseM) && std::isfinite(b.eavesM) && b.widthM > 0 &&
                    b.widthM < 1000 && b.depthM > 0 && b.depthM < 1000 && b.eavesM > b.baseM &&
                    b.eavesM - b.baseM < 1000 && b.wall < kWallColours.size() &&
                    std::uint8_t(b.roof) <= 1 && b.storeys >= 1 && b.storeys <= 6 &&
                    b.storeyDm >= 20 && b.storeyDm <= 60;
    if (!ok) throw InputError(path + ": a building with sizes out of range");
  }
  return out;
}

} // namespace macchia::town
