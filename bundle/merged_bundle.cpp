// A merged island (`macchia merge`, docs/tiling.md) read as one bundle: the
// index (bundle.json) names the tiles' bundles and their cores' regions; the
// island's grids are the merge's GDAL mosaics, its maps the tiles' pasted
// together, its terrain, cover and town the tiles' own files.
#include "bundle/bundle.hpp"
#include "bundle/bundle_files.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "geo/geotiff.hpp"
#include "io/image_file.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <tuple>

namespace macchia::bundle {

namespace fs = std::filesystem;

namespace {

// The maps a renderer can hold as one texture (GL_MAX_TEXTURE_SIZE is 16384
// on llvmpipe and most GPUs): a larger island's are shrunk to it.
constexpr int kMaxMapPx = 16384;

bool plainId(const std::string& id) {
  return !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

// The island's map, a tile's at a time, each pasted where its texels begin
// (they are the island's texels). Over kMaxMapPx a side, each tile's map is
// shrunk by the island's whole factor before it is pasted at its corner over
// the factor: the island's map is never held at full size.
class MapMosaic {
public:
  MapMosaic(int w, int h, std::string what)
      : factor_((std::max(w, h) + kMaxMapPx - 1) / kMaxMapPx)
      , w_((w + factor_ - 1) / factor_)
      , h_((h + factor_ - 1) / factor_)
      , what_(std::move(what)) {}
  void paste(const io::Image8& full, std::array<int, 2> at) {
    const io::Image8 img = factor_ > 1 ? io::shrinkImage(full, factor_) : io::Image8{};
    const io::Image8& src = factor_ > 1 ? img : full;
    at = {at[0] / factor_, at[1] / factor_};
    if (out_.pixels.empty())
      out_ = {w_, h_, src.channels,
              std::vector<std::uint8_t>(std::size_t(w_) * std::size_t(h_) * src.channels, 0)};
    if (src.channels != out_.channels)
      throw InputError("render: the tiles' " + what_ + "s have different channel counts");
    for (int y = std::max(0, -at[1]); y < src.height && at[1] + y < h_; ++y) {
      const int x0 = std::max(0, -at[0]), x1 = std::min(src.width, w_ - at[0]);
      if (x1 > x0)
        std::copy_n(src.at(x0, y), std::size_t(x1 - x0) * src.channels,
                    out_.at(at[0] + x0, at[1] + y));
    }
  }
  io::Image8 take() { return std::move(out_); }

private:
  int factor_, w_, h_;
  std::string what_;
  io::Image8 out_;
};

} // namespace

void BundleReader::openMerged(const fs::path& dir) {
  using namespace detail;
  using json = nlohmann::json;
  SceneBundle& b = header_;
  b.dir = dir;
  files_->merged = true;
  const fs::path indexPath = dir / kMergedIndexFile;
  const std::string where = "render: " + indexPath.string();
  json index;
  try {
    // A regular file of a sane size (a FIFO or a 10 GB file is refused by name).
    index = json::parse(geo::readRegularFile(indexPath.string(), 64u << 20, "render"));
  } catch (const json::exception& e) {
    throw InputError(where + " is not JSON (" + e.what() + ")");
  }
  struct Entry {
    std::string id;
    fs::path dir;
    int col0, row0, cols, rows;
  };
  std::vector<Entry> entries;
  int islandCols = 0, islandRows = 0;
  double cornerX = 0, cornerY = 0;
  try {
    if (!index.is_object() || index.value("format", "") != kMergedIndexFormat)
      throw InputError(where + ": format \"" + kMergedIndexFormat + "\" expected");
    if (index.at("version") != kMergedIndexVersion)
      throw InputError(where + ": version " + std::to_string(kMergedIndexVersion) +
                       " expected (merge the job again with this macchia)");
    regionM_ = index.at("region_m").get<double>();
    if (!(regionM_ >= 8 && regionM_ <= 1024))
      throw InputError(where + ": region_m: 8..1024 expected");
    islandCols = index.at("regions").at(0).get<int>();
    islandRows = index.at("regions").at(1).get<int>();
    if (!(islandCols >= 1 && islandRows >= 1 && double(islandCols) * islandRows <= 1e8))
      throw InputError(where + ": regions: two counts of at least 1 expected");
    cornerX = index.at("regions_corner_m").at(0).get<double>();
    cornerY = index.at("regions_corner_m").at(1).get<double>();
    if (!(std::isfinite(cornerX) && std::isfinite(cornerY) && std::abs(cornerX) < 1e8 &&
          std::abs(cornerY) < 1e8))
      throw InputError(where + ": regions_corner_m: two finite coordinates expected");
    const auto& tiles = index.at("tiles");
    if (!tiles.is_array() || tiles.empty() || tiles.size() > 100000)
      throw InputError(where + ": tiles: 1..100000 tiles expected");
    for (const auto& t : tiles) {
      Entry e;
      e.id = t.at("id").get<std::string>();
      if (!plainId(e.id))
        throw InputError(where + ": tiles: an id of letters, digits, _ and - expected");
      const fs::path rel = t.at("dir").get<std::string>();
      if (rel.empty() || rel.is_absolute())
        throw InputError(where + ": tile " + e.id + ": dir: a path relative to the index expected");
      e.dir = (dir / rel).lexically_normal();
      if (!fs::is_directory(e.dir))
        throw InputError(where + ": tile " + e.id + ": no bundle at " + e.dir.string() +
                         " (the merged folder and the job's tiles move together)");
      const auto& c = t.at("core_regions");
      e.col0 = c.at(0).get<int>(), e.row0 = c.at(1).get<int>();
      e.cols = c.at(2).get<int>(), e.rows = c.at(3).get<int>();
      if (!(e.col0 >= 0 && e.row0 >= 0 && e.cols >= 1 && e.rows >= 1 &&
            e.col0 <= islandCols - e.cols && e.row0 <= islandRows - e.rows))
        throw InputError(where + ": tile " + e.id + ": core_regions: a window of the island's " +
                         std::to_string(islandCols) + " x " + std::to_string(islandRows) +
                         " regions expected");
      entries.push_back(std::move(e));
    }
  } catch (const json::exception& e) {
    throw InputError(where + " lacks a key or holds a value of another type (" + e.what() + ")");
  }
  // Every region in one tile at most.
  files_->regionPart.assign(std::size_t(islandCols) * std::size_t(islandRows), -1);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    for (int r = e.row0; r < e.row0 + e.rows; ++r)
      for (int c = e.col0; c < e.col0 + e.cols; ++c) {
        int& owner = files_->regionPart[std::size_t(r) * std::size_t(islandCols) + std::size_t(c)];
        if (owner >= 0)
          throw InputError(where + ": tiles " + entries[std::size_t(owner)].id + " and " + e.id +
                           " both hold region " + std::to_string(c) + "," + std::to_string(r));
        owner = int(k);
      }
  }

  // The island: its frame and coast from the merge's report, its grids from
  // the merge's mosaics.
  const json report = readReport(dir);
  try {
    const auto& f = report.at("frame");
    const double lat = f.at("origin_lat"), lon = f.at("origin_lon");
    b.frame = f.at("projection") == "utm" ? geo::LocalFrame::utm(lat, lon)
                                          : geo::LocalFrame::enu(lat, lon);
    b.seaLevelM = report.at("coast").at("sea_level_m");
    b.elevationM = geo::readLocalGeoTiff(need(dir, "dem_local.vrt").string(), b.frame);
    b.grid = b.elevationM.spec();
    if (f.at("width") != b.grid.width || f.at("height") != b.grid.height)
      throw InputError(
          "render: " + (dir / "dem_local.vrt").string() + " is " + std::to_string(b.grid.width) +
          " x " + std::to_string(b.grid.height) +
          " cells; report.json frame says otherwise (a tile missing from the mosaic?)");
  } catch (const json::exception& e) {
    throw InputError("render: " + (dir / "report.json").string() +
                     " lacks a key the renderer needs (" + e.what() + ")");
  }
  regions_ = scatter::RegionGrid::over(b.grid, regionM_);
  if (regions_.cols != islandCols || regions_.rows != islandRows ||
      std::abs(cornerX - b.grid.xMinM) > 1e-3 * b.grid.cellM ||
      std::abs(cornerY - b.grid.yMaxM) > 1e-3 * b.grid.cellM)
    throw InputError(where + ": regions and regions_corner_m are not the regions of " +
                     (dir / "dem_local.vrt").string());
  // The corner's own bits, which the tiles placed their plants from.
  regions_.xMinM = cornerX, regions_.yMaxM = cornerY;
  b.shoreDistanceM = geo::readLocalGeoTiff(need(dir, "shore_distance.vrt").string(), b.frame);
  if (!(b.shoreDistanceM.spec() == b.grid))
    throw InputError("render: " + (dir / "shore_distance.vrt").string() +
                     " is not on dem_local.vrt's grid");
  readWater(report, dir / "report.json", dir / "water_mask.vrt", b);
  readSkyView(dir / "sky_view.vrt", b);

  // The tiles: the scene's textures, species and light from the first; the
  // maps, the town and the streets from all.
  std::vector<json> reports;
  for (const Entry& e : entries)
    reports.push_back(readReport(e.dir));
  readLight(reports.front(), entries.front().dir, b);
  if (b.lightMoment) { // the island's sun, at its centre (a tile's is at the tile's)
    const geo::LonLat c = b.centreLonLat();
    b.sun = geo::sunPosition(*b.lightMoment, c.lat, c.lon);
  }
  readSplat(reports.front(), entries.front().dir, b, false);
  b.species = readSpecies(entries.front().dir / "species.json");
  const double cell = b.grid.cellM;
  // Where each tile's maps go; they are read once the island's size is known.
  struct MapPlace {
    fs::path dir;
    std::array<int, 2> at;
  };
  std::vector<MapPlace> mapPlaces;
  int mapCount = 0;
  int mapW = 0, mapH = 0;
  std::set<std::tuple<std::int64_t, bool, bool>> footprintsSeen;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Entry& e = entries[k];
    const json& r = reports[k];
    const std::string rp = (e.dir / "report.json").string();
    Part part;
    part.dir = e.dir;
    part.col0 = e.col0, part.row0 = e.row0, part.cols = e.cols, part.rows = e.rows;
    try {
      const auto& t = r.at("tile");
      if (t.at("core_regions") != json{e.col0, e.row0, e.cols, e.rows})
        throw InputError("render: " + rp + " tile.core_regions are not " + indexPath.string() +
                         "'s for " + e.id);
      const auto& f = r.at("frame");
      const double x = f.at("x_min_m").get<double>(), y = f.at("y_max_m").get<double>();
      part.demWidth = f.at("width").get<int>(), part.demHeight = f.at("height").get<int>();
      part.demCol0 = int(std::lround((x - b.grid.xMinM) / cell));
      part.demRow0 = int(std::lround((b.grid.yMaxM - y) / cell));
      if (!(std::abs(f.at("cell_m").get<double>() - cell) < 1e-9 * cell && part.demCol0 >= 0 &&
            part.demRow0 >= 0 && part.demWidth >= 1 && part.demHeight >= 1 &&
            part.demCol0 + part.demWidth <= b.grid.width &&
            part.demRow0 + part.demHeight <= b.grid.height))
        throw InputError("render: " + rp + " frame: a window of the island's DEM cells expected");
      if (r.contains("splat")) {
        const auto& s = r["splat"];
        const double splatCell = s.at("cell_m").get<double>();
        const int maps_ = s.at("maps").get<int>();
        if (!(splatCell > 0) || maps_ != reports.front()["splat"].at("maps").get<int>())
          throw InputError("render: " + rp + " splat: the first tile's maps expected");
        // Where its texels begin (older reports: at its DEM grid's corner).
        const double sx = s.value("x_min_m", x), sy = s.value("y_max_m", y);
        const std::array<int, 2> at{int(std::lround((sx - b.grid.xMinM) / splatCell)),
                                    int(std::lround((b.grid.yMaxM - sy) / splatCell))};
        const int w = s.at("width").get<int>(), h = s.at("height").get<int>();
        // Sizes from the headers, before any pixel is decoded.
        for (int m = 0; m <= maps_; ++m) {
          const fs::path p =
              need(e.dir, m < maps_ ? "splat_" + std::to_string(m) + ".png" : "colormap.png");
          const io::ImageSize z = io::imageSize(p.string());
          if (z.width != w || z.height != h)
            throw InputError("render: " + p.string() + " is not report.json splat's size");
        }
        if (!(at[0] >= 0 && at[1] >= 0 && w <= 65536 && h <= 65536 && at[0] <= 1'000'000 - w &&
              at[1] <= 1'000'000 - h))
          throw InputError("render: " + rp + " splat: texels within the island expected");
        mapCount = maps_;
        mapPlaces.push_back({e.dir, at});
        mapW = std::max(mapW, at[0] + w), mapH = std::max(mapH, at[1] + h);
      }
    } catch (const json::exception& ex) {
      throw InputError("render: " + rp + " lacks a key of a tile's report (" + ex.what() + ")");
    }
    if (fs::exists(e.dir / "buildings.bin"))
      for (auto& v : town::readBuildingsFile((e.dir / "buildings.bin").string()))
        b.buildings.push_back(std::move(v));
    // An OSM building on a seam is in both tiles' extracts: drawn once.
    if (fs::exists(e.dir / "footprints.bin"))
      for (auto& v : town::readFootprintsFile((e.dir / "footprints.bin").string()))
        if (v.osmId == 0 || footprintsSeen.insert({v.osmId, v.relation, v.part}).second)
          b.footprints.push_back(std::move(v));
    if (fs::exists(e.dir / "roads.bin"))
      for (auto& v : town::readRoadsFile((e.dir / "roads.bin").string()))
        b.roads.push_back(std::move(v));
    files_->parts.push_back(std::move(part));
  }
  if (mapPlaces.empty()) return;
  if (mapPlaces.size() != entries.size())
    throw InputError("render: " + indexPath.string() + ": some tiles have splat maps, some not");
  for (int m = 0; m <= mapCount; ++m) { // the splat maps, then the colour map
    const std::string name = m < mapCount ? "splat_" + std::to_string(m) + ".png" : "colormap.png";
    MapMosaic mosaic(mapW, mapH, m < mapCount ? "splat map" : "colour map");
    for (const MapPlace& p : mapPlaces)
      mosaic.paste(io::readImage8((p.dir / name).string()), p.at);
    if (m < mapCount)
      b.splatMaps.push_back(mosaic.take());
    else
      b.colourMap = mosaic.take();
  }
}

} // namespace macchia::bundle
