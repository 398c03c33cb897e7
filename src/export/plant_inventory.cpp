#include "export/plant_inventory.hpp"

#include "geo/geojson.hpp"
#include "geo/point_layer.hpp"
#include "io/output_bundle.hpp"

#include <charconv>
#include <cmath>
#include <tbb/parallel_for.h>

namespace macchia::exporting {

namespace {
const char* kKinds[] = {"grass", "shrub", "tree", "rock"};

double currentHeight(const scatter::Plant& p, const scatter::SpeciesDef& d) {
  return p.heightM * (p.radiusM / d.radiusM);
}

// printf's "%.{digits}f" (both round the exact binary value correctly), faster.
void fixed(std::string& out, double v, int digits) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
  out.append(buf, r.ptr);
}
} // namespace

void writePlantsGeoPackage(const std::string& path, const std::vector<scatter::Plant>& plants,
                           const std::vector<scatter::SpeciesDef>& species,
                           const geo::LocalFrame& frame) {
  geo::PointLayer layer;
  layer.name = "plants";
  layer.description = "Macchia high-cover plants";
  geo::CodedDomain names{"species", "Macchia species, in species.json order", {}};
  for (const auto& s : species)
    names.values.push_back(s.name);
  layer.domains = {names,
                   {"plant_kind", "Macchia plant kind", {std::begin(kKinds), std::end(kKinds)}}};
  const std::size_t n = plants.size();
  layer.points.resize(n);
  layer.columns = {{"species", true, "species", std::vector<float>(n)},
                   {"kind", true, "plant_kind", std::vector<float>(n)},
                   {"height_m", false, "", std::vector<float>(n)},
                   {"radius_m", false, "", std::vector<float>(n)},
                   {"crown_radius_m", false, "", std::vector<float>(n)},
                   {"age", true, "", std::vector<float>(n)}};
  for (std::size_t i = 0; i < n; ++i) {
    const scatter::Plant& p = plants[i];
    const auto& d = species.at(p.species);
    layer.points[i] = {double(p.x), double(p.y)};
    layer.columns[0].values[i] = float(p.species);
    layer.columns[1].values[i] = float(int(d.kind));
    layer.columns[2].values[i] = float(currentHeight(p, d));
    layer.columns[3].values[i] = p.radiusM;
    layer.columns[4].values[i] = float(scatter::crownRadiusM(d, p));
    layer.columns[5].values[i] = float(p.age);
  }
  geo::writePointGeoPackage(path, std::move(layer), frame);
}

void writePlantsCsv(const std::string& path, const std::vector<scatter::Plant>& plants,
                    const std::vector<scatter::SpeciesDef>& species, const geo::LocalFrame& frame,
                    const geo::Grid<float>& elevationM, const geo::TerrainSurface& ground) {
  // Chunks formatted in parallel, joined in order; written checked (a full
  // disk is an error, not a short file).
  constexpr std::size_t kChunk = 16384;
  const std::size_t chunks = (plants.size() + kChunk - 1) / kChunk;
  std::vector<std::string> parts(chunks);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    std::string& f = parts[c];
    f.reserve(kChunk * 112);
    for (std::size_t i = c * kChunk; i < std::min(plants.size(), (c + 1) * kChunk); ++i) {
      const scatter::Plant& p = plants[i];
      const auto& d = species[p.species];
      const geo::LonLat ll = frame.toLonLat(p.x, p.y);
      const double scale = p.radiusM / d.radiusM;
      f += d.name;
      f += ',';
      f += kKinds[int(d.kind)];
      f += ',';
      fixed(f, p.x, 3), f += ',';
      fixed(f, p.y, 3), f += ',';
      fixed(f, ground.terrainM(p.x, p.y), 3), f += ',';
      fixed(f, ll.lon, 8), f += ',';
      fixed(f, ll.lat, 8), f += ',';
      fixed(f, geo::sampleBilinear(elevationM, p.x, p.y), 3), f += ',';
      fixed(f, p.rotation * 360.0 / 256.0, 2), f += ',';
      fixed(f, scale, 4), f += ',';
      f += std::to_string(int(p.age));
      f += ',';
      fixed(f, p.radiusM, 3), f += ',';
      fixed(f, p.heightM * scale, 3), f += ',';
      fixed(f, scatter::crownRadiusM(d, p), 3);
      f += '\n';
    }
  });
  std::string all =
      "species,kind,x_m,y_m,z_m,lon,lat,elevation_m,rotation_deg,scale,age,radius_m,height_m,"
      "crown_radius_m\n";
  std::size_t size = all.size();
  for (const auto& p : parts)
    size += p.size();
  all.reserve(size);
  for (auto& p : parts) {
    all += p;
    std::string().swap(p);
  }
  io::writeFileAtomic(path, all);
}

void writePlantsGeoJson(const std::string& path, const std::vector<scatter::Plant>& plants,
                        const std::vector<scatter::SpeciesDef>& species,
                        const geo::LocalFrame& frame) {
  std::vector<geo::Feature> features;
  features.reserve(plants.size());
  for (const scatter::Plant& p : plants) {
    const auto& d = species[p.species];
    geo::Feature f;
    f.kind = geo::Feature::Kind::Point;
    f.parts = {{{double(p.x), double(p.y)}}};
    f.properties = {{"species", d.name},
                    {"kind", std::string(kKinds[int(d.kind)])},
                    {"height_m", std::round(currentHeight(p, d) * 1000.0) / 1000.0},
                    {"radius_m", std::round(double(p.radiusM) * 1000.0) / 1000.0},
                    {"crown_radius_m", std::round(scatter::crownRadiusM(d, p) * 1000.0) / 1000.0},
                    {"age", std::int64_t(p.age)}};
    features.push_back(std::move(f));
  }
  geo::writeGeoJson(path, features, frame, "plants");
}

} // namespace macchia::exporting
