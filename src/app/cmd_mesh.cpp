// `macchia mesh HEIGHTMAP --cell 10 --zmax 500 --error 1 -o out.glb`: mesh a
// plain heightmap and print one JSON object (what the benchmark runs). PNGs
// are read with libpng here; other rasters through the loader the program
// gives (GDAL in macchia-app; macchia-mesh hands them to macchia-app).
#include "app/commands.hpp"
#include "geo/error.hpp"
#include "io/png_heightmap.hpp"
#include "mesh/gltf_writer.hpp"
#include "mesh/mesher.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

namespace macchia::app {

namespace {
// At most 2^28 samples (1 GiB of floats): a header claiming more is refused
// before anything is allocated.
constexpr double kMaxSamples = double(1u << 28);

// A 16-bit PNG (value x zmax / 65535 is metres) as a grid whose cell centres
// are the samples (pixel is point); any other file through `other`.
geo::Grid<float> loadHeightmap(const std::string& path, double cellM, double zmax,
                               const HeightmapLoader& other) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") return other(path, cellM);
  const io::PngHeightmap img = io::readPngHeightmap(path, kMaxSamples);
  geo::Grid<float> g(
      geo::GridSpec{img.width, img.height, -0.5 * cellM, (img.height - 0.5) * cellM, cellM});
  for (std::size_t i = 0; i < g.values().size(); ++i)
    g.values()[i] = float(img.values[i] * zmax / 65535.0);
  return g;
}
} // namespace

void addMeshCommand(CLI::App& app, int& exitCode, HeightmapLoader loadOther) {
  auto* cmd =
      app.add_subcommand("mesh", "Mesh a plain heightmap to an error bound and write glTF; prints "
                                 "triangles, vertices, max/RMS error and seconds as JSON");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto cell = std::make_shared<double>(10.0);
  auto zmax = std::make_shared<double>(500.0);
  auto error = std::make_shared<double>(1.0);
  auto tile = std::make_shared<double>(0.0);
  auto lods = std::make_shared<int>(1);
  cmd->add_option("HEIGHTMAP", *in,
                  "16-bit PNG (value x zmax / 65535 = metres) or a GDAL raster in metres")
      ->required();
  cmd->add_option("--cell", *cell, "Sample spacing, metres")->check(CLI::PositiveNumber);
  cmd->add_option("--zmax", *zmax, "Height of PNG value 65535, metres")->check(CLI::PositiveNumber);
  cmd->add_option("--error", *error, "Vertical error bound, metres")->check(CLI::PositiveNumber);
  cmd->add_option("--tile", *tile,
                  "Tile side in samples, 8..4096; 0 (the default) chooses: 256, or 8 tiles "
                  "across if smaller");
  cmd->add_option("--lods", *lods, "Levels of detail (bounds doubling)")->check(CLI::Range(1, 8));
  cmd->add_option("-o,--output", *out, "Output .glb")->required();
  cmd->callback([=, &exitCode, loadOther = std::move(loadOther)] {
    // CLI11's PositiveNumber lets nan through: every number is checked here.
    auto within = [](const char* name, double v, double lo, double hi) {
      if (!(v >= lo && v <= hi))
        throw InputError(std::string("mesh ") + name + ": expected a number in " + shownNumber(lo) +
                         ".." + shownNumber(hi) + ", got " + shownNumber(v));
    };
    within("--cell", *cell, 0.001, 100000);
    within("--zmax", *zmax, 0.001, 100000);
    within("--error", *error, 0.0001, 10000);
    if (*tile != 0) within("--tile", *tile, 8, 4096);
    if (std::filesystem::is_directory(*out))
      throw InputError("mesh -o: " + *out + " is a folder; give the .glb's file name");
    const geo::Grid<float> h = loadHeightmap(*in, *cell, *zmax, loadOther);
    mesh::MeshSettings s;
    s.errorBoundM = *error;
    s.lods = *lods;
    s.pixelIsArea = false;
    const int span = std::max(h.width(), h.height()) - 1;
    const double tileSamples =
        *tile > 0 ? *tile : std::max(32.0, std::min(256.0, std::ceil(span / 8.0)));
    s.tileM = tileSamples * *cell;
    const auto t0 = std::chrono::steady_clock::now();
    const mesh::TerrainMesh m = mesh::buildTerrainMesh(h, s);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string tmp = *out + ".tmp";
    mesh::writeTerrainGlb(tmp, m);
    std::filesystem::rename(tmp, *out);
    nlohmann::ordered_json j = {{"triangles", m.triangles()}, {"vertices", m.vertices()},
                                {"tiles", m.tiles.size()},    {"max_error_m", m.maxErrorM},
                                {"rms_error_m", m.rmsErrorM}, {"error_bound_m", *error},
                                {"seconds", seconds}};
    std::printf("%s\n", j.dump().c_str());
    exitCode = 0;
  });
}

} // namespace macchia::app
