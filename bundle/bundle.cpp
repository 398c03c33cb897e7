#include "bundle/bundle.hpp"

#include "bundle/bundle_files.hpp"
#include "bundle/tiny_gltf.hpp"
#include "geo/error.hpp"
#include "geo/geotiff.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

namespace macchia::bundle {

namespace fs = std::filesystem;

namespace detail {

fs::path need(const fs::path& dir, const std::string& name) {
  const fs::path p = dir / name;
  if (!fs::exists(p))
    throw InputError("render: " + dir.string() + " is not a complete scene bundle: " + name +
                     " is missing (build it with macchia build)");
  return p;
}

template <class T> const T* accessorData(const tinygltf::Model& m, int index, std::size_t& count) {
  const auto& a = m.accessors.at(std::size_t(index));
  const auto& v = m.bufferViews.at(std::size_t(a.bufferView));
  count = a.count;
  return reinterpret_cast<const T*>(m.buffers.at(std::size_t(v.buffer)).data.data() + v.byteOffset +
                                    a.byteOffset);
}

TileLodData lodFromNode(const tinygltf::Model& m, const tinygltf::Node& node) {
  TileLodData lod;
  const auto& prim = m.meshes.at(std::size_t(node.mesh)).primitives.at(0);
  std::size_t n = 0, nn = 0, nt = 0, ni = 0;
  const float* pos = accessorData<float>(m, prim.attributes.at("POSITION"), n);
  const float* nrm = accessorData<float>(m, prim.attributes.at("NORMAL"), nn);
  const float* uv = accessorData<float>(m, prim.attributes.at("TEXCOORD_0"), nt);
  const std::uint32_t* idx = accessorData<std::uint32_t>(m, prim.indices, ni);
  if (nn != n || nt != n) throw InputError("render: terrain.glb: attribute counts differ");
  lod.vertices.reserve(n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    // glTF (x east, y up, z south) back to local (x east, y north, z up).
    lod.vertices.insert(lod.vertices.end(),
                        {pos[3 * i], -pos[3 * i + 2], pos[3 * i + 1], nrm[3 * i], -nrm[3 * i + 2],
                         nrm[3 * i + 1], uv[2 * i], uv[2 * i + 1]});
  }
  lod.indices.assign(idx, idx + ni);
  for (std::uint32_t k : lod.indices)
    if (k >= n) throw InputError("render: terrain.glb: an index is out of range");
  if (node.extras.Has("error_bound_m"))
    lod.errorBoundM = node.extras.Get("error_bound_m").GetNumberAsDouble();
  return lod;
}

} // namespace detail

geo::LonLat SceneBundle::centreLonLat() const {
  return frame.toLonLat(0.5 * (grid.xMinM + grid.xMaxM()), 0.5 * (grid.yMinM() + grid.yMaxM));
}

std::size_t SceneBundle::triangles(int lod) const {
  std::size_t t = 0;
  for (const auto& tile : tiles)
    t += tile.lods[std::size_t(std::min<int>(lod, int(tile.lods.size()) - 1))].indices.size() / 3;
  return t;
}

const geo::TerrainSurface& SceneBundle::surface() const {
  std::lock_guard lock(surface_.mutex);
  if (!surface_.surface) {
    auto s = std::make_unique<geo::MeshSurface>(elevationM, seaLevelM, &shoreDistanceM);
    for (const TileData& t : tiles)
      if (!t.lods.empty())
        s->addTriangles(t.lods[0].vertices.data(), 8, t.lods[0].vertices.size() / 8,
                        t.lods[0].indices.data(), t.lods[0].indices.size());
    s->finish();
    surface_.surface = std::move(s);
  }
  return *surface_.surface;
}

namespace detail {

nlohmann::json readReport(const fs::path& dir) {
  try {
    return nlohmann::json::parse(std::ifstream(need(dir, "report.json")));
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render: " + (dir / "report.json").string() + " is not JSON (" + e.what() +
                     ")");
  }
}

void readLight(const nlohmann::json& report, const fs::path& dir, SceneBundle& b) {
  const std::string path = (dir / "report.json").string();
  try {
    if (report.contains("light") && report["light"].contains("datetime_utc")) {
      const auto& l = report["light"];
      b.lightMoment =
          geo::parseIsoTime(l.at("datetime_utc").get<std::string>(), path + " light.datetime_utc");
      const double az = l.at("sun_azimuth_deg"), el = l.at("sun_elevation_deg");
      if (!(az >= -360 && az <= 720 && el >= -90 && el <= 90))
        throw InputError(
            "render: " + path +
            " light: sun_azimuth_deg -360..720 and sun_elevation_deg -90..90 expected");
      b.sun = geo::SunPosition{az, el};
    }
    if (report.contains("light") && report["light"].contains("visibility_km")) {
      const double v = report["light"].at("visibility_km");
      if (!(v >= 1 && v <= 500))
        throw InputError("render: " + path + " light.visibility_km: 1..500 expected");
      b.visibilityM = v * 1000;
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render: " + path + " light: " + e.what());
  }
}

void readSplat(const nlohmann::json& report, const fs::path& dir, SceneBundle& b, bool maps) {
  if (!report.contains("splat")) return;
  const auto& s = report["splat"];
  const std::string path = (dir / "report.json").string();
  // Sizes are checked from the headers before any pixel is decoded: a
  // bundle's PNG claiming 30000 x 30000 must not cost a gigabyte.
  auto sized = [&](const fs::path& p, int w, int h, bool exact) {
    const io::ImageSize z = io::imageSize(p.string());
    if (exact ? (z.width != w || z.height != h) : (z.width > w || z.height > h))
      throw InputError("render: " + p.string() + " is " + std::to_string(z.width) + " x " +
                       std::to_string(z.height) + " pixels; expected " + (exact ? "" : "at most ") +
                       std::to_string(w) + " x " + std::to_string(h) + " (report.json splat)");
    return io::readImage8(p.string());
  };
  int sw = 0, sh = 0, count = 0;
  try {
    sw = s.at("width").get<int>(), sh = s.at("height").get<int>(), count = s.at("maps").get<int>();
    if (sw < 1 || sh < 1 || sw > 65536 || sh > 65536 || count < 0 || count > 8)
      throw InputError("render: " + path + " splat: width/height 1..65536 and maps 0..8 expected");
    if (s.contains("detail_tint")) {
      const double k = s["detail_tint"].get<double>();
      if (!(k >= 0 && k <= 1))
        throw InputError("render: " + path + " splat.detail_tint: expected 0..1");
      b.detailTint = k;
    }
    for (const auto& t : s.at("textures")) {
      GroundTexture g;
      g.name = t.at("name");
      g.tileM = t.at("tile_m");
      g.image = sized(need(dir, t.at("file").get<std::string>()), 4096, 4096, false);
      b.textures.push_back(std::move(g));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render: " + path + " splat: " + e.what());
  }
  if (!maps) return;
  for (int m = 0; m < count; ++m)
    b.splatMaps.push_back(sized(need(dir, "splat_" + std::to_string(m) + ".png"), sw, sh, true));
  b.colourMap = sized(need(dir, "colormap.png"), sw, sh, true);
}

std::vector<SpeciesInfo> readSpecies(const fs::path& file) {
  std::vector<SpeciesInfo> out;
  if (!fs::exists(file)) return out;
  try {
    for (const auto& j : nlohmann::json::parse(std::ifstream(file))) {
      SpeciesInfo s;
      s.def.name = j.at("name");
      const std::string kind = j.at("kind");
      s.def.kind = kind == "grass"   ? scatter::SpeciesKind::Grass
                   : kind == "shrub" ? scatter::SpeciesKind::Shrub
                   : kind == "tree"  ? scatter::SpeciesKind::Tree
                                     : scatter::SpeciesKind::Rock;
      s.def.heightMinM = j.at("height_m")[0];
      s.def.heightMaxM = j.at("height_m")[1];
      s.def.radiusM = j.at("radius_m");
      if (j.contains("crown_radius_m")) { // bundles before it: the collision radius
        s.def.crownMinM = j.at("crown_radius_m")[0];
        s.def.crownMaxM = j.at("crown_radius_m")[1];
      }
      for (int c = 0; c < 3; ++c)
        s.def.colour[std::size_t(c)] = std::uint8_t(j.at("colour")[std::size_t(c)].get<int>());
      s.model = j.at("model");
      out.push_back(std::move(s));
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render: " + file.string() + " is broken (" + e.what() + ")");
  }
  return out;
}

void readWater(const nlohmann::json& report, const fs::path& reportPath, const fs::path& maskFile,
               SceneBundle& b) {
  b.waterMask = geo::Grid<std::uint16_t>(b.shoreDistanceM.spec(), 0);
  if (fs::is_regular_file(maskFile) && report.contains("water")) {
    try {
      for (const auto& l : report["water"].at("lakes").at("items")) {
        const double v = l.at("level_m").get<double>();
        if (!(v >= -12000 && v <= 12000))
          throw InputError("render: " + reportPath.string() +
                           " water.lakes: level_m -12000..12000 expected");
        b.lakeLevelsM.push_back(v);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError("render: " + reportPath.string() + " water.lakes: " + e.what());
    }
    geo::Grid<float> mask = geo::readLocalGeoTiff(maskFile.string(), b.frame);
    if (!(mask.spec() == b.elevationM.spec()))
      throw InputError("render: " + maskFile.string() + " is not on the DEM's grid");
    for (std::size_t i = 0; i < mask.values().size(); ++i) {
      const float v = mask.values()[i];
      if (!(v >= 0 && v < float(b.lakeLevelsM.size() + 2)))
        throw InputError("render: " + maskFile.string() + " holds " + std::to_string(v) +
                         ", which report.json water.lakes does not list");
      b.waterMask.values()[i] = std::uint16_t(v);
    }
    b.lakes = lakeSurfaces(b.waterMask, b.lakeLevelsM);
  } else {
    for (std::size_t i = 0; i < b.waterMask.values().size(); ++i)
      b.waterMask.values()[i] = b.shoreDistanceM.values()[i] < 0 ? 1 : 0;
  }
}

void readSkyView(const fs::path& file, SceneBundle& b) {
  if (!fs::is_regular_file(file)) return;
  const geo::Grid<float> sky = geo::readLocalGeoTiff(file.string(), b.frame);
  if (!(sky.spec() == b.elevationM.spec())) return; // the renderer computes its own
  b.skyView = geo::Grid<std::uint8_t>(b.elevationM.spec(), 255);
  for (std::size_t i = 0; i < sky.values().size(); ++i) {
    const float v = sky.values()[i];
    b.skyView.values()[i] = std::uint8_t(std::isfinite(v) ? std::clamp(v, 0.0f, 255.0f) : 255.0f);
  }
}

std::vector<TileData> readTerrainGlb(const fs::path& file) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader([](tinygltf::Image*, const int, std::string*, std::string*, int, int,
                           const unsigned char*, int, void*) { return true; },
                        nullptr);
  std::string err, warn;
  if (!fs::is_regular_file(file))
    throw InputError("render: " + file.string() + " is missing (build it with macchia build)");
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, file.string()))
    throw InputError("render: cannot read " + file.string() + " (" + err + ")");
  std::vector<TileData> tiles;
  for (int n : model.scenes.at(0).nodes) {
    const tinygltf::Node& node = model.nodes.at(std::size_t(n));
    TileData t;
    if (node.extras.Has("tile")) {
      t.col = node.extras.Get("tile").Get(0).GetNumberAsInt();
      t.row = node.extras.Get("tile").Get(1).GetNumberAsInt();
    }
    t.lods.push_back(lodFromNode(model, node));
    auto lod = node.extensions.find("MSFT_lod");
    if (lod != node.extensions.end())
      for (std::size_t i = 0; i < lod->second.Get("ids").ArrayLen(); ++i)
        t.lods.push_back(lodFromNode(
            model,
            model.nodes.at(std::size_t(lod->second.Get("ids").Get(int(i)).GetNumberAsInt()))));
    t.boxMin = {1e30f, 1e30f, 1e30f};
    t.boxMax = {-1e30f, -1e30f, -1e30f};
    const auto& v = t.lods[0].vertices;
    for (std::size_t i = 0; i < v.size(); i += 8)
      for (int k = 0; k < 3; ++k)
        t.boxMin[k] = std::min(t.boxMin[k], v[i + k]),
        t.boxMax[k] = std::max(t.boxMax[k], v[i + k]);
    tiles.push_back(std::move(t));
  }
  return tiles;
}

} // namespace detail

BundleReader::BundleReader(const fs::path& dir)
    : files_(std::make_shared<Files>()) {
  if (!fs::is_directory(dir)) throw InputError("render: no scene bundle at " + dir.string());
  if (fs::exists(dir / kMergedIndexFile)) {
    openMerged(dir);
    return;
  }
  using namespace detail;
  SceneBundle& b = header_;
  b.dir = dir;
  const nlohmann::json report = readReport(dir);
  try {
    if (report.contains("partial"))
      throw InputError("render: " + dir.string() + " is a partial bundle (macchia build --until " +
                       report["partial"].value("until", std::string("?")) +
                       "): it has no terrain to draw; build the scene whole");
    const auto& f = report.at("frame");
    const double lat = f.at("origin_lat"), lon = f.at("origin_lon");
    b.frame = f.at("projection") == "utm" ? geo::LocalFrame::utm(lat, lon)
                                          : geo::LocalFrame::enu(lat, lon);
    b.grid = {f.at("width"), f.at("height"), f.at("x_min_m"), f.at("y_max_m"), f.at("cell_m")};
    b.seaLevelM = report.at("coast").at("sea_level_m");
  } catch (const nlohmann::json::exception& e) {
    throw InputError("render: " + (dir / "report.json").string() +
                     " lacks a key the renderer needs (" + e.what() + ")");
  }
  readLight(report, dir, b);

  if (report.contains("scatter") && report["scatter"].contains("region_m"))
    regionM_ = report["scatter"]["region_m"].get<double>();
  regions_ = scatter::RegionGrid::over(b.grid, regionM_);
  if (report.contains("tile")) {
    // A tile of a tiled build: its regions are its core's on the island's
    // grid, whose corner is not its DEM grid's (docs/tiling.md).
    const auto bad = [&](const char* what) {
      return InputError("render: " + (dir / "report.json").string() + " tile." + what);
    };
    try {
      const auto& t = report["tile"];
      const double x = t.at("regions_corner_m").at(0).get<double>();
      const double y = t.at("regions_corner_m").at(1).get<double>();
      const int cols = t.at("core_regions").at(2).get<int>();
      const int rows = t.at("core_regions").at(3).get<int>();
      if (!(std::abs(x - b.grid.xMinM) <= regionM_ && std::abs(y - b.grid.yMaxM) <= regionM_))
        throw bad("regions_corner_m: within a region of the DEM grid's corner expected");
      if (!(cols >= 1 && rows >= 1 && cols * regionM_ <= b.grid.widthM() + regionM_ &&
            rows * regionM_ <= b.grid.heightM() + regionM_))
        throw bad("core_regions: the regions over the DEM grid expected");
      regions_.xMinM = x, regions_.yMaxM = y;
      regions_.cols = regions_.islandCols = cols;
      regions_.rows = regions_.islandRows = rows;
      regions_.widthM = cols * regionM_, regions_.heightM = rows * regionM_;
    } catch (const nlohmann::json::exception& e) {
      throw bad((std::string("regions_corner_m, core_regions: numbers expected (") + e.what() + ")")
                    .c_str());
    }
  }
  readSplat(report, dir, b, true);
  b.species = readSpecies(dir / "species.json");
  b.elevationM = geo::readLocalGeoTiff(need(dir, "dem_local.tif").string(), b.frame);
  b.shoreDistanceM = geo::readLocalGeoTiff(need(dir, "shore_distance.tif").string(), b.frame);
  if (fs::exists(dir / "buildings.bin"))
    b.buildings = town::readBuildingsFile((dir / "buildings.bin").string());
  if (fs::exists(dir / "footprints.bin"))
    b.footprints = town::readFootprintsFile((dir / "footprints.bin").string());
  if (fs::exists(dir / "roads.bin")) b.roads = town::readRoadsFile((dir / "roads.bin").string());
  readWater(report, dir / "report.json", dir / "water_mask.tif", b);
  readSkyView(dir / "sky_view.tif", b);
  Part whole;
  whole.dir = dir;
  whole.cols = regions_.cols, whole.rows = regions_.rows;
  whole.demWidth = b.grid.width, whole.demHeight = b.grid.height;
  files_->parts.push_back(std::move(whole));
}

const std::vector<TileData>& BundleReader::terrainTiles() const {
  std::call_once(files_->tilesOnce, [&] {
    if (!files_->merged) {
      files_->tiles = detail::readTerrainGlb(detail::need(header_.dir, "terrain.glb"));
      return;
    }
    // A merged island: every tile's mesh tiles (on the island's lattice, so
    // their indices are the island's), their UVs moved from the tile's maps
    // to the island's.
    const geo::GridSpec& g = header_.grid;
    std::set<std::pair<int, int>> seen;
    for (const detail::Part& p : files_->parts) {
      for (TileData& t : detail::readTerrainGlb(detail::need(p.dir, "terrain.glb"))) {
        if (!seen.insert({t.col, t.row}).second)
          throw InputError("render: " + (p.dir / "terrain.glb").string() + ": mesh tile " +
                           std::to_string(t.col) + "," + std::to_string(t.row) +
                           " is another tile's too (a plan of another mesh.tile_m?)");
        for (TileLodData& lod : t.lods)
          for (std::size_t i = 0; i < lod.vertices.size(); i += 8) {
            lod.vertices[i + 6] =
                float((double(lod.vertices[i + 6]) * p.demWidth + p.demCol0) / g.width);
            lod.vertices[i + 7] =
                float((double(lod.vertices[i + 7]) * p.demHeight + p.demRow0) / g.height);
          }
        files_->tiles.push_back(std::move(t));
      }
    }
  });
  return files_->tiles;
}

std::optional<TileData> BundleReader::terrainTile(int col, int row) const {
  for (const TileData& t : terrainTiles())
    if (t.col == col && t.row == row) return t;
  return std::nullopt;
}

bool BundleReader::hasCover() const {
  return !header_.species.empty();
}

void BundleReader::openCover() const {
  std::call_once(files_->coverOnce, [&] {
    if (!hasCover()) return;
    const auto& sp = header_.species;
    for (detail::Part& part : files_->parts) {
      // The regions the part's files must hold: the bundle's, or a merged
      // tile's window of the island's.
      const scatter::RegionGrid want =
          files_->merged ? regions_.window(part.col0, part.row0, part.cols, part.rows) : regions_;
      auto same = [&](const scatter::RegionGrid& g) {
        return g.cols == want.cols && g.rows == want.rows &&
               std::abs(g.regionM - want.regionM) < 1e-9 && std::abs(g.xMinM - want.x0(0)) < 0.01 &&
               std::abs(g.yMaxM - want.y1(0)) < 0.01;
      };
      auto grass = scatter::openGrassFile(detail::need(part.dir, "grass.bin").string());
      auto plants = scatter::openPlantsFile(detail::need(part.dir, "plants.bin").string());
      for (const auto* f : {grass.get(), plants.get()})
        if (!same(f->regions()))
          throw InputError("render: " + f->path() +
                           ": its regions differ from report.json's grid and scatter.region_m");
      if (grass->names().size() > 16)
        throw InputError("render: " + grass->path() + ": more than 16 grass species");
      std::vector<int> species;
      for (const std::string& name : grass->names()) {
        int k = -1;
        for (std::size_t i = 0; i < sp.size(); ++i)
          if (sp[i].def.name == name && !sp[i].def.highCover()) k = int(i);
        if (k < 0)
          throw InputError("render: " + grass->path() + ": grass species \"" + name +
                           "\" is not a grass species of species.json");
        species.push_back(k);
      }
      if (&part == &files_->parts.front())
        files_->grassSpecies = species;
      else if (species != files_->grassSpecies)
        throw InputError("render: " + grass->path() + ": its grass species are not " +
                         files_->parts.front().grass->path() + "'s");
      if (plants->names().size() != sp.size())
        throw InputError("render: " + plants->path() + ": names " +
                         std::to_string(plants->names().size()) + " species; species.json has " +
                         std::to_string(sp.size()));
      part.grass = std::move(grass);
      part.plants = std::move(plants);
    }
  });
}

const std::vector<int>& BundleReader::grassSpecies() const {
  openCover();
  return files_->grassSpecies;
}

std::vector<scatter::GrassInstance> BundleReader::grass(int region) const {
  openCover();
  const detail::Part* part = files_->partOf(region);
  if (!part || !part->grass) return {};
  const int local = files_->merged ? part->localRegion(regions_, region) : region;
  auto g = scatter::readGrassRegion(*part->grass, local);
  const std::size_t n = files_->grassSpecies.size();
  for (const auto& gi : g)
    if (std::size_t(gi.grassIndex()) >= n)
      throw InputError("render: " + part->grass->path() + ": region " + std::to_string(local) +
                       " has an instance of grass species " + std::to_string(gi.grassIndex()) +
                       "; the file names " + std::to_string(n));
  return g;
}

std::vector<scatter::PlacedPlant> BundleReader::plants(int region) const {
  openCover();
  std::vector<scatter::PlacedPlant> out;
  const detail::Part* part = files_->partOf(region);
  if (!part || !part->plants) return out;
  const int local = files_->merged ? part->localRegion(regions_, region) : region;
  const auto& sp = header_.species;
  for (const auto& p : scatter::readPlantsRegion(*part->plants, local)) {
    if (p.species >= sp.size() || !sp[p.species].def.highCover())
      throw InputError("render: " + part->plants->path() + ": region " + std::to_string(local) +
                       " has a plant of species " + std::to_string(p.species) +
                       ", not a high-cover species of species.json");
    if (!std::isfinite(p.z) || std::abs(p.z) > 1e5)
      throw InputError("render: " + part->plants->path() + ": region " + std::to_string(local) +
                       " has a plant at height " + std::to_string(p.z));
    // A merged island's plants stand on its own region corners (the bits the
    // whole island's build gives); a bundle's on its file's.
    out.push_back(files_->merged ? scatter::placed(regions_, region, p)
                                 : scatter::placed(part->plants->regions(), region, p));
  }
  return out;
}

const scatter::GrassField& BundleReader::grassField() const {
  std::call_once(files_->grassOnce, [&] {
    if (!hasCover()) return;
    auto& g = files_->grass;
    const auto& parts = files_->parts;
    g.regions = !files_->merged && parts[0].grass ? parts[0].grass->regions() : regions_;
    g.species = grassSpecies();
    g.perRegion.resize(std::size_t(regions_.count()));
    for (int r = 0; r < regions_.count(); ++r)
      g.perRegion[std::size_t(r)] = grass(r);
  });
  return files_->grass;
}

SceneBundle loadBundle(const fs::path& dir) {
  BundleReader reader(dir);
  // The reader is ours alone: its parts move into the bundle, nothing is copied.
  reader.terrainTiles();
  reader.grassField();
  std::vector<scatter::PlacedPlant> plants;
  for (int r = 0; r < reader.regions().count(); ++r) {
    auto p = reader.plants(r);
    plants.insert(plants.end(), p.begin(), p.end());
  }
  SceneBundle b = std::move(reader.header_);
  b.tiles = std::move(reader.files_->tiles);
  b.grass = std::move(reader.files_->grass);
  b.plants = std::move(plants);
  return b;
}

} // namespace macchia::bundle

namespace macchia::bundle {

SceneBundle openBundle(const fs::path& dir) {
  auto reader = std::make_shared<BundleReader>(dir);
  reader->terrainTiles();
  // The cover files' headers and indexes are checked now, not mid-frame.
  if (reader->hasCover()) (void)reader->grassSpecies();
  SceneBundle b = reader->header();
  b.tiles = std::move(reader->files_->tiles); // the reader's copy is not used again
  b.cover = std::move(reader);
  return b;
}

} // namespace macchia::bundle
