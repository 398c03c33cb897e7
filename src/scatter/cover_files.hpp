#pragma once
// The cover in the DIR bundle, as the renderer pages it in: grass.bin and
// plants.bin hold every instance, grouped by region behind an index, so that a
// viewer reads the regions near the camera and nothing else. plants.csv (one
// row per high-cover plant) is an inventory for people, read back by tests.
#include "scatter/plants.hpp"

#include <memory>
#include <string>
#include <vector>

namespace macchia::scatter {

// grass.bin and plants.bin, little endian:
//   magic ("MACGRASS" / "MACPLANT"), u32 version (grass 3, plants 2), u32 record bytes,
//   f64 x_min, f64 y_max, f64 region_m, i32 cols, i32 rows,
//   u32 name count, per name: u16 length + bytes (grass: the grass species in
//   grass-index order; plants: every species of the scene, in scene order),
//   per region (cols x rows, row-major): u32 count (each region starts where the last ends),
//   then the records, region by region (GrassInstance: 4 bytes, PlantInstance: 16).
void writeGrassFile(const std::string& path, const GrassField& grass,
                    const std::vector<std::string>& speciesNames);
void writePlantsFile(const std::string& path, const RegionGrid& regions,
                     const std::vector<std::vector<PlantInstance>>& perRegion,
                     const std::vector<std::string>& speciesNames);

// One of the two files opened for reading by region: the header and index are
// read and checked against the file's size; records are read on request with
// pread (thread-safe). Throws InputError naming the file and what is wrong.
class RegionFile {
public:
  RegionFile(const std::string& path, const char magic[8], std::uint32_t version,
             std::uint32_t recordBytes);
  ~RegionFile();
  RegionFile(const RegionFile&) = delete;
  RegionFile& operator=(const RegionFile&) = delete;
  const RegionGrid& regions() const { return regions_; }
  const std::vector<std::string>& names() const { return names_; }
  std::size_t count(int region) const;
  std::size_t total() const { return total_; }
  // The region's records into `out` (count(region) x record bytes).
  void read(int region, void* out) const;
  const std::string& path() const { return path_; }

private:
  std::string path_;
  int fd_ = -1;
  std::uint32_t recordBytes_;
  RegionGrid regions_;
  std::vector<std::string> names_;
  std::vector<std::uint64_t> first_;
  std::vector<std::uint32_t> count_;
  std::uint64_t dataStart_ = 0, total_ = 0;
};

std::unique_ptr<RegionFile> openGrassFile(const std::string& path);
std::unique_ptr<RegionFile> openPlantsFile(const std::string& path);
std::vector<GrassInstance> readGrassRegion(const RegionFile& f, int region);
std::vector<PlantInstance> readPlantsRegion(const RegionFile& f, int region);
// Every region at once; `speciesNames` gets the file's grass species names.
GrassField readGrassFile(const std::string& path, std::vector<std::string>* speciesNames = nullptr);

// A plant as drawn: local metres, its current height and crown radius (the
// crown as drawn, plants.bin's radius; the collision radius is in plants.gpkg).
struct PlacedPlant {
  double x = 0, y = 0, z = 0, radiusM = 0, heightM = 0, rotationDeg = 0;
  int species = 0; // index into the scene's species list
  int age = 0;
};
PlacedPlant placed(const RegionGrid& regions, int region, const PlantInstance& p);
// The renderer's record of a plant of `region` (the inverse of placed(), to 1/65536 of a region).
PlantInstance plantInstance(const RegionGrid& regions, int region, const Plant& p, double z,
                            double heightM, double crownM);

// plants.csv as written by the build: the instances back, for tests.
struct PlantRow {
  std::string species;
  double x = 0, y = 0, z = 0, radiusM = 0, heightM = 0, rotationDeg = 0, scale = 1, crownM = 0;
  int age = 0;
};
std::vector<PlantRow> readPlantsCsv(const std::string& path);

} // namespace macchia::scatter
