#include "app/tiled_merge.hpp"

#include "app/tiled_run.hpp"
#include "bundle/bundle.hpp"
#include "geo/error.hpp"
#include "geo/files.hpp"
#include "io/json_file.hpp"
#include "io/output_bundle.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gdal_utils.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace macchia::app {

namespace merging {
using json = nlohmann::ordered_json;

std::string xmlEscaped(const std::string& s) {
  std::string o;
  for (char c : s)
    o += c == '&'   ? "&amp;"
         : c == '<' ? "&lt;"
         : c == '>' ? "&gt;"
         : c == '"' ? "&quot;"
                    : std::string(1, c);
  return o;
}

// A raster mosaic of the tiles' files: the tiles' grids are windows of the
// island's cells, so the VRT is the island's grid again. The sources' paths
// are made relative to `dir` (where the VRT will be): the folders move together.
void rasterMosaic(const std::string& vrt, const std::vector<std::string>& sources,
                  const fs::path& dir) {
  std::vector<const char*> names;
  for (const auto& s : sources)
    names.push_back(s.c_str());
  int usageError = 0;
  GDALDatasetH ds =
      GDALBuildVRT(vrt.c_str(), int(names.size()), nullptr, names.data(), nullptr, &usageError);
  if (!ds || usageError)
    throw OutputError("merge: " + vrt + ": GDAL could not build the mosaic (" +
                      CPLGetLastErrorMsg() + ")");
  CPLErrorReset();
  GDALClose(ds); // writes the VRT (void in GDAL 3.6: its error is the last one)
  std::error_code ec;
  if (CPLGetLastErrorType() == CE_Failure || !std::filesystem::is_regular_file(vrt, ec))
    throw OutputError("merge: " + vrt + ": GDAL could not write it (" + CPLGetLastErrorMsg() + ")");
  std::string text = geo::readRegularFile(vrt, 1u << 30, "merge");
  for (const auto& src : sources) {
    const std::string from = "<SourceFilename relativeToVRT=\"0\">" + xmlEscaped(src) + "<";
    const std::string to = "<SourceFilename relativeToVRT=\"1\">" +
                           xmlEscaped(fs::path(src).lexically_relative(dir).string()) + "<";
    for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
      text.replace(at, from.size(), to);
  }
  io::writeFileAtomic(vrt, text);
}

// An OGR union layer over one layer of each tile's file, paths relative to
// the VRT (the folder moves with the job).
std::string unionLayer(const std::string& name, const fs::path& out,
                       const std::vector<std::pair<std::string, fs::path>>& sources) {
  std::string x = "<OGRVRTDataSource>\n  <OGRVRTUnionLayer name=\"" + name + "\">\n";
  for (const auto& [id, path] : sources)
    x += "    <OGRVRTLayer name=\"" + xmlEscaped(id) + "\"><SrcDataSource relativeToVRT=\"1\">" +
         xmlEscaped(path.lexically_relative(out).string()) + "</SrcDataSource><SrcLayer>" + name +
         "</SrcLayer></OGRVRTLayer>\n";
  return x + "  </OGRVRTUnionLayer>\n</OGRVRTDataSource>\n";
}

} // namespace merging

MergeResult mergeJob(const fs::path& jobIn, const fs::path& out, bool force) {
  using merging::json;
  const JobPlan plan = readJobPlan(jobIn);
  const fs::path& job = plan.job;
  std::vector<std::string> missing;
  std::error_code ec;
  for (const auto& t : plan.tasks)
    if (!fs::is_regular_file(job / "tiles" / t.id / "tile.json", ec)) missing.push_back(t.id);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 8; ++k)
      list += (k ? ", " : "") + missing[k];
    if (missing.size() > 8) list += ", ...";
    throw InputError("merge: " + std::to_string(missing.size()) + " of " +
                     std::to_string(plan.tasks.size()) + " tiles are not built (" + list +
                     "): run macchia run " + jobIn.string() + " first");
  }
  const fs::path outAbs = fs::absolute(out).lexically_normal();
  GDALAllRegister();
  io::OutputBundle bundle(outAbs, "merge", force);
  MergeResult result;
  result.dir = outAbs;
  result.tiles = plan.tasks.size();

  std::vector<json> reports;
  for (const auto& t : plan.tasks)
    reports.push_back(io::readJsonFile(job / "tiles" / t.id / "report.json", "merge"));

  // What the staging folder's paths are relative to: OUT's place (a sibling).
  const fs::path staging = fs::path(bundle.path("report.json")).parent_path();
  // The rasters every tile has, as mosaics.
  for (const char* name : {"dem_local", "classes", "sea_mask", "water_mask", "shore_distance",
                           "slope", "aspect", "sky_view", "image_local", "colormap", "albedo",
                           "splat_0", "splat_1", "splat_2", "splat_3", "splat_4", "splat_5"}) {
    std::vector<std::string> sources;
    for (const auto& t : plan.tasks) {
      const fs::path p = job / "tiles" / t.id / (std::string(name) + ".tif");
      if (fs::is_regular_file(p, ec)) sources.push_back(p.string());
    }
    if (sources.size() != plan.tasks.size()) continue;
    merging::rasterMosaic(bundle.path(std::string(name) + ".vrt"), sources, staging);
  }
  // The inventories as union layers.
  for (const auto& [layer, file] :
       {std::pair{"plants", "plants.gpkg"}, std::pair{"buildings", "buildings.geojson"},
        std::pair{"roads", "roads.geojson"}}) {
    std::vector<std::pair<std::string, fs::path>> sources;
    for (const auto& t : plan.tasks)
      if (fs::is_regular_file(job / "tiles" / t.id / file, ec))
        sources.emplace_back(t.id, job / "tiles" / t.id / file);
    if (sources.empty()) continue;
    io::writeFileAtomic(bundle.path(std::string(layer) + ".vrt"),
                        merging::unionLayer(layer, staging, sources));
  }
  // The coast is the island's, from the one global pass.
  if (fs::is_regular_file(job / "global" / "coast.geojson", ec))
    fs::copy_file(job / "global" / "coast.geojson", bundle.path("coast.geojson"));

  // The island's figures: sums where they sum, shares recomputed.
  const json global = io::readJsonFile(job / "global" / "report.json", "merge");
  json report = json::object();
  report["merged"] = {{"job", job.string()}, {"tiles", plan.tasks.size()}};
  for (const char* key : {"scene", "seed", "frame", "classes", "coast", "water"})
    if (global.contains(key)) report[key] = global[key];
  std::map<std::string, std::uint64_t> plants, expected, placed;
  std::uint64_t buildings = 0, triangles = 0, removed = 0, grass = 0;
  json tiles = json::array();
  for (std::size_t k = 0; k < reports.size(); ++k)
    try {
      const json& r = reports[k];
      std::uint64_t tilePlants = 0;
      if (r.contains("plants"))
        for (const auto& [name, n] : r["plants"].items())
          plants[name] += n.get<std::uint64_t>(), tilePlants += n.get<std::uint64_t>();
      if (r.contains("scatter") && r["scatter"].contains("density"))
        for (const auto& [name, d] : r["scatter"]["density"].items()) {
          expected[name] += d.value("expected", std::uint64_t(0));
          placed[name] += d.value("placed", std::uint64_t(0));
        }
      if (r.contains("scatter") && r["scatter"].contains("grid"))
        grass += r["scatter"]["grid"].value("instances", std::uint64_t(0));
      if (r.contains("buildings")) {
        buildings += r["buildings"].value("count", std::uint64_t(0));
        removed += r["buildings"].value("plants_removed", std::uint64_t(0));
      }
      if (r.contains("mesh")) triangles += r["mesh"].value("triangles", std::uint64_t(0));
      tiles.push_back(
          {{"id", plan.tasks[k].id},
           {"dir", (job / "tiles" / plan.tasks[k].id).string()},
           {"tile", r.value("tile", json::object())},
           {"plants", tilePlants},
           {"mesh_triangles", r.contains("mesh") ? r["mesh"].value("triangles", 0) : 0},
           {"buildings", r.contains("buildings") ? r["buildings"].value("count", 0) : 0}});
    } catch (const nlohmann::json::exception& e) {
      throw InputError("merge: " + (job / "tiles" / plan.tasks[k].id / "report.json").string() +
                       ": a figure of another type than a build writes (" + e.what() + ")");
    }
  report["plants"] = plants;
  json density = json::object();
  for (const auto& [name, e] : expected)
    density[name] = {{"expected", e},
                     {"placed", placed[name]},
                     {"placed_over_expected",
                      e ? std::round(double(placed[name]) / double(e) * 1e4) / 1e4 : 0.0}};
  report["scatter"] = {{"density", density}, {"grass_instances", grass}};
  report["buildings"] = {{"count", buildings}, {"plants_removed", removed}};
  report["mesh"] = {{"triangles", triangles}};
  report["tiles"] = tiles;
  io::writeFileAtomic(bundle.path("report.json"), report.dump(2) + "\n");

  // The index that makes OUT a bundle (bundle/bundle.hpp): the tiles' own
  // bundles by relative path, each with its core's regions on the island's.
  const json planJson = io::readJsonFile(job / "plan.json", "merge");
  json index;
  try {
    const auto& f = planJson.at("frame");
    const auto& g = planJson.at("grids");
    index = {{"format", macchia::bundle::kMergedIndexFormat},
             {"version", macchia::bundle::kMergedIndexVersion},
             {"region_m", g.at("region_m")},
             {"regions", g.at("island_regions")},
             {"regions_corner_m", {f.at("x_min_m"), f.at("y_max_m")}},
             {"tiles", json::array()}};
    for (std::size_t k = 0; k < reports.size(); ++k)
      index["tiles"].push_back(
          {{"id", plan.tasks[k].id},
           {"dir", (job / "tiles" / plan.tasks[k].id).lexically_relative(staging).string()},
           {"core_regions", reports[k].at("tile").at("core_regions")}});
  } catch (const nlohmann::json::exception& e) {
    throw InputError("merge: " + (job / "plan.json").string() +
                     " or a tile's report.json tile: " + e.what());
  }
  io::writeFileAtomic(bundle.path(macchia::bundle::kMergedIndexFile), index.dump(2) + "\n");
  bundle.commit();
  result.files = bundle.files();
  return result;
}

} // namespace macchia::app
