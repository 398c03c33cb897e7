#include "tiles/export_tiles.hpp"

#include "bundle/walk_path.hpp"
#include "geo/colour_space.hpp"
#include "geo/error.hpp"
#include "io/output_bundle.hpp"
#include "models/plant_models.hpp"
#include "tiles/terrain_tree.hpp"
#include "tiles/tile_content.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <tbb/parallel_for.h>

namespace macchia::tiles {

using json = nlohmann::ordered_json;
namespace fs = std::filesystem;

namespace {

constexpr double kWaterBlocksPerNode = 128;

json boxJson(const Box& b) {
  return {{"box", b.json()}};
}

// A tile's box back from its JSON.
Box boxOf(const json& tile) {
  const std::array<double, 12> v = tile["boundingVolume"]["box"];
  Box b;
  b.centre = {v[0], v[1], v[2]};
  for (std::size_t k = 0; k < 3; ++k)
    b.halfAxes[k] = {v[3 + 3 * k], v[4 + 3 * k], v[5 + 3 * k]};
  return b;
}

// A union of boxes, as a box in the first one's axes (a parent holds its children).
Box enclose(const std::vector<Box>& boxes) {
  Box out = boxes.front();
  std::array<geo::Ecef, 3> axis;
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (std::size_t k = 0; k < 3; ++k) {
    const auto& h = out.halfAxes[k];
    const double n = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    axis[k] = {h[0] / n, h[1] / n, h[2] / n};
  }
  for (const Box& b : boxes)
    for (int corner = 0; corner < 8; ++corner) {
      geo::Ecef p = b.centre;
      for (std::size_t k = 0; k < 3; ++k) {
        const double s = (corner >> k) & 1 ? 1.0 : -1.0;
        for (std::size_t j = 0; j < 3; ++j)
          p[j] += s * b.halfAxes[k][j];
      }
      for (std::size_t k = 0; k < 3; ++k) {
        double d = 0;
        for (std::size_t j = 0; j < 3; ++j)
          d += (p[j] - out.centre[j]) * axis[k][j];
        lo[k] = std::min(lo[k], d), hi[k] = std::max(hi[k], d);
      }
    }
  geo::Ecef c = out.centre;
  for (std::size_t k = 0; k < 3; ++k)
    for (std::size_t j = 0; j < 3; ++j) {
      c[j] += 0.5 * (lo[k] + hi[k]) * axis[k][j];
      out.halfAxes[k][j] = 0.5 * (hi[k] - lo[k]) * axis[k][j];
    }
  out.centre = c;
  return out;
}

} // namespace

ExportStats exportTiles(const ExportOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(o.maxTexturePx >= 64 && o.maxTexturePx <= 4096))
    throw InputError("export-tiles --texture-px: expected 64..4096");
  if (!(std::isfinite(o.coverBlockM) && o.coverBlockM >= 32 && o.coverBlockM <= 4096))
    throw InputError("export-tiles --cover-block-m: expected 32..4096 metres");
  if (!(o.grassPerBlock >= 0 && o.grassPerBlock <= 1000000))
    throw InputError("export-tiles --grass-per-block: expected 0..1000000");
  if (!(o.modelLod >= 0 && o.modelLod <= 2))
    throw InputError("export-tiles --model-lod: expected 0, 1 or 2");
  const bundle::SceneBundle scene = bundle::openBundle(o.bundle);
  std::vector<CameraPath> paths;
  for (const auto& file : o.paths) {
    const bundle::WalkPath w = bundle::readWalkPath(file, scene);
    paths.push_back({fs::path(file).stem().string(), w.fps, bundle::walkPoses(w, scene)});
  }
  io::OutputBundle out(o.out, "tiles", o.force);
  std::mutex pathLock; // OutputBundle records its files: one caller at a time
  auto pathFor = [&](const std::string& name) {
    std::lock_guard<std::mutex> l(pathLock);
    return out.path(name);
  };
  // The geoid over the scene, with the frame's corners.
  const geo::GridSpec& g = scene.grid;
  geo::LonLatBox box{1e9, 1e9, -1e9, -1e9};
  for (double x : {g.xMinM, g.xMaxM()})
    for (double y : {g.yMinM(), g.yMaxM}) {
      const auto ll = scene.frame.toLonLat(x, y);
      box.west = std::min(box.west, ll.lon), box.east = std::max(box.east, ll.lon);
      box.south = std::min(box.south, ll.lat), box.north = std::max(box.north, ll.lat);
    }
  const geo::Geoid geoid(box);
  const geo::GlobePlacement globe(scene.frame, geoid);
  ExportStats st;

  // Terrain: every node's content, in parallel.
  const TerrainTree tree = terrainTree(scene.tiles);
  st.levels = tree.levels;
  std::vector<Box> boxes(tree.nodes.size());
  std::vector<double> errors(tree.nodes.size());
  std::vector<std::size_t> triangles(tree.nodes.size());
  auto terrainUri = [&](const TerrainNode& n) {
    return "tiles/t" + std::to_string(n.level) + "_" + std::to_string(n.col) + "_" +
           std::to_string(n.row) + ".glb";
  };
  const WaterLevel waterLevel = waterLevelOf(scene);
  tbb::parallel_for(std::size_t(0), tree.nodes.size(), [&](std::size_t i) {
    double e = 0;
    const NodeMesh m = nodeMesh(scene.tiles, tree, int(i), e, waterLevel);
    errors[i] = std::max(e, tree.nodes[i].errorM);
    triangles[i] = m.indices.size() / 3;
    // The water in blocks as coarse as the node (at most ~128 a side).
    const TerrainNode& n = tree.nodes[i];
    const int blockCells =
        std::max(1, int(std::ceil((n.maxX - n.minX) / scene.grid.cellM / kWaterBlocksPerNode)));
    const NodeWater water = nodeWater(scene, n.minX, n.minY, n.maxX, n.maxY, blockCells);
    boxes[i] = writeTerrainContent(pathFor(terrainUri(n)), m, scene.colourMap, globe,
                                   o.maxTexturePx, water);
  });
  st.terrainContents = tree.nodes.size();

  // Cover: blocks of whole scatter regions, each under the leaf it lies in.
  // leaf node -> its cover tiles by block: made in parallel, written in block
  // order (the same tileset.json on every run)
  std::map<int, std::map<int, json>> coverOf;
  std::map<int, double> coverHeight; // leaf node -> its tallest cover
  if (scene.cover && scene.cover->hasCover()) {
    const ModelLibrary lib = writeModelLibrary(scene, pathFor, o.modelLod);
    const scatter::RegionGrid& rg = scene.cover->regions();
    const int per = std::max(1, int(std::lround(o.coverBlockM / rg.regionM)));
    const int bcols = (rg.cols + per - 1) / per, brows = (rg.rows + per - 1) / per;
    scatter::GrassField field;
    field.regions = rg;
    field.species = scene.cover->grassSpecies();
    std::vector<std::vector<const town::Building*>> townOf(std::size_t(bcols) * brows);
    const double blockM = per * rg.regionM;
    for (const auto& b : scene.buildings) {
      const int bc = int(std::floor((b.x - rg.xMinM) / blockM)),
                br = int(std::floor((rg.yMaxM - b.y) / blockM));
      if (bc >= 0 && bc < bcols && br >= 0 && br < brows)
        townOf[std::size_t(br) * bcols + bc].push_back(&b);
    }
    std::vector<std::vector<const town::Footprint*>> footprintsOf(std::size_t(bcols) * brows);
    for (const auto& f : scene.footprints) {
      if (!f.drawn || f.indices.empty()) continue;
      const auto bb = f.bounds();
      const int bc = int(std::floor((0.5 * (bb[0] + bb[2]) - rg.xMinM) / blockM)),
                br = int(std::floor((rg.yMaxM - 0.5 * (bb[1] + bb[3])) / blockM));
      if (bc >= 0 && bc < bcols && br >= 0 && br < brows)
        footprintsOf[std::size_t(br) * bcols + bc].push_back(&f);
    }
    std::vector<std::vector<const town::Road*>> roadsOf(std::size_t(bcols) * brows);
    for (const auto& r : scene.roads) {
      if (r.indices.empty()) continue;
      const auto& m = r.line[r.line.size() / 2];
      const int bc = int(std::floor((m[0] - rg.xMinM) / blockM)),
                br = int(std::floor((rg.yMaxM - m[1]) / blockM));
      if (bc >= 0 && bc < bcols && br >= 0 && br < brows)
        roadsOf[std::size_t(br) * bcols + bc].push_back(&r);
    }
    // A grass point's colour: its species' blade texture, averaged where
    // opaque (the species' own `colour` is for plots and legends).
    std::vector<std::array<std::uint8_t, 3>> grassColour(scene.species.size());
    for (std::size_t s = 0; s < scene.species.size(); ++s) {
      if (scene.species[s].def.highCover()) continue;
      const io::Image8 t = models::makeGrassTexture(scene.species[s].def,
                                                    models::modelSeed(scene.species[s].def.name));
      std::array<double, 3> sum{};
      double n = 0;
      for (int y = 0; y < t.height; ++y)
        for (int x = 0; x < t.width; ++x) {
          const std::uint8_t* p = t.at(x, y);
          if (t.channels == 4 && p[3] < 128) continue;
          for (std::size_t k = 0; k < 3; ++k)
            sum[k] += geo::srgb8ToLinear(p[k]);
          ++n;
        }
      for (std::size_t k = 0; k < 3; ++k)
        grassColour[s][k] = geo::linearToSrgb8(n > 0 ? sum[k] / n : 0.5);
    }
    std::mutex lock;
    const geo::TerrainSurface& ground = scene.surface();
    tbb::parallel_for(0, bcols * brows, [&](int bi) {
      const int bc = bi % bcols, br = bi / bcols;
      CoverBlock block;
      block.buildings = townOf[std::size_t(bi)];
      block.footprints = footprintsOf[std::size_t(bi)];
      block.roads = roadsOf[std::size_t(bi)];
      std::vector<std::pair<int, scatter::GrassInstance>> grass;
      for (int r = br * per; r < std::min(rg.rows, (br + 1) * per); ++r)
        for (int c = bc * per; c < std::min(rg.cols, (bc + 1) * per); ++c) {
          const int region = r * rg.cols + c;
          auto p = scene.cover->plants(region);
          block.plants.insert(block.plants.end(), p.begin(), p.end());
          for (const auto& gi : scene.cover->grass(region))
            grass.emplace_back(region, gi);
        }
      const std::size_t step =
          o.grassPerBlock == 0
              ? 0
              : std::max<std::size_t>(1, (grass.size() + o.grassPerBlock - 1) / o.grassPerBlock);
      for (std::size_t k = 0; step && k < grass.size(); k += step) {
        const auto [region, gi] = grass[k];
        const int s = field.speciesOf(gi);
        if (s < 0) continue;
        const auto xy = field.position(region, gi);
        block.grass.push_back({float(xy[0]), float(xy[1]), float(ground.terrainM(xy[0], xy[1]))});
        block.grassColour.push_back(grassColour[std::size_t(s)]);
      }
      if (block.plants.empty() && block.grass.empty() && block.buildings.empty() &&
          block.footprints.empty() && block.roads.empty())
        return;
      const double cx = rg.xMinM + (bc + 0.5) * blockM, cy = rg.yMaxM - (br + 0.5) * blockM;
      CoverCounts counts;
      const std::string uri = "tiles/c" + std::to_string(bc) + "_" + std::to_string(br) + ".glb";
      const Box b = writeCoverContent(pathFor(uri), block, lib, scene, globe, cx, cy, counts);
      double tallest = 0;
      for (const auto& p : block.plants)
        tallest = std::max(tallest, p.heightM);
      for (const auto* bd : block.buildings)
        tallest = std::max(tallest, double(bd->eavesM - bd->baseM) + bd->ridgeM());
      for (const auto* fp : block.footprints)
        tallest = std::max(tallest, double(fp->topM - fp->baseM));
      // The leaf whose extent holds the block's centre (the nearest one else).
      int leaf = -1;
      double best = 1e300;
      for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
        const TerrainNode& t = tree.nodes[n];
        if (t.tile < 0) continue;
        const double dx = std::max({t.minX - cx, 0.0, cx - t.maxX}),
                     dy = std::max({t.minY - cy, 0.0, cy - t.maxY});
        if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, leaf = int(n);
      }
      std::lock_guard<std::mutex> l(lock);
      st.plants += counts.plants, st.grass += counts.grass, st.buildings += counts.buildings;
      st.roads += counts.roads;
      ++st.coverContents;
      coverOf[leaf][bi] = json{{"boundingVolume", boxJson(b)},
                               {"geometricError", 0.0},
                               {"content", {{"uri", uri}}},
                               {"extras",
                                {{"plants", counts.plants},
                                 {"grass_points", counts.grass},
                                 {"buildings", counts.buildings},
                                 {"roads", counts.roads}}}};
      coverHeight[leaf] = std::max(coverHeight[leaf], tallest);
    });
  }

  // The tree: bottom up, so a parent's error and box hold its children's.
  std::vector<json> tiles(tree.nodes.size());
  for (std::size_t i = tree.nodes.size(); i-- > 0;) {
    const TerrainNode& n = tree.nodes[i];
    std::vector<Box> all{boxes[i]};
    json children = json::array();
    double error = errors[i];
    if (n.tile >= 0) {
      // A leaf: its cover added (ADD) near it. Leaving the cover out is an
      // error of its tallest plant or building.
      auto it = coverOf.find(int(i));
      if (it != coverOf.end()) {
        for (auto& [block, c] : it->second) {
          all.push_back(boxOf(c));
          children.push_back(std::move(c));
        }
        error = std::max(error, coverHeight[int(i)]);
      }
    } else {
      for (int c : n.children) {
        error = std::max(error, tiles[std::size_t(c)]["geometricError"].get<double>() + 1e-3);
        all.push_back(boxOf(tiles[std::size_t(c)]));
        children.push_back(std::move(tiles[std::size_t(c)]));
      }
    }
    st.triangles += n.tile >= 0 ? triangles[i] : 0;
    json t = {{"boundingVolume", boxJson(enclose(all))},
              {"geometricError", error},
              {"refine", n.tile >= 0 ? "ADD" : "REPLACE"},
              {"content", {{"uri", terrainUri(n)}}},
              {"extras",
               {{"level", n.level},
                {"source_lod", n.sourceLod},
                {"simplified", n.simplified},
                {"mesh_error_m", errors[i]},
                {"triangles", triangles[i]}}}};
    if (!children.empty()) t["children"] = std::move(children);
    tiles[i] = std::move(t);
  }
  st.rootErrorM = tiles[0]["geometricError"].get<double>();
  // The root's own error: the whole island left out (its height range).
  double lo = 1e300, hi = -1e300;
  for (float v : scene.elevationM.values())
    lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
  json tileset = {{"asset", {{"version", "1.1"}, {"generator", "Macchia export-tiles"}}},
                  {"geometricError", std::max(st.rootErrorM * 2, hi - lo)},
                  {"root", std::move(tiles[0])}};
  io::writeFileAtomic(pathFor("tileset.json"), tileset.dump(1) + "\n");

  json meta = {{"scene", scene.dir.filename().string()},
               {"frame", frameOnGlobe(scene, globe)},
               {"light", writeLight(scene, pathFor)},
               {"paths", pathsJson(paths)},
               {"geoid", {{"grid", fs::path(geoid.path()).filename().string()}}},
               {"tiles",
                {{"levels", st.levels},
                 {"terrain", st.terrainContents},
                 {"cover", st.coverContents},
                 {"model_lod", o.modelLod},
                 {"grass_per_block", o.grassPerBlock}}}};
  // A first view: over the scene's centre, looking north and down.
  bundle::CameraRequest first;
  first.aglM = 400;
  first.pitchDeg = -25;
  first.fovDeg = 60;
  const bundle::CameraPose pose = bundle::resolveCamera(scene, first);
  meta["camera"] = {pose.position.x, pose.position.y, pose.position.z,
                    pose.headingDeg, pose.pitchDeg,   pose.fovDeg};
  io::writeFileAtomic(pathFor("macchia.json"), meta.dump() + "\n");
  copyViewer(pathFor);
  out.commit();
  for (const auto& e : fs::recursive_directory_iterator(o.out))
    if (e.is_regular_file()) st.bytes += e.file_size();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

} // namespace macchia::tiles
