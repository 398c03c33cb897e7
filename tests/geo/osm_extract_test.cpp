// The OpenStreetMap reader (issue 37) against the same extract read apart,
// with OGR and GDAL's own osmconf.ini: the buildings, highways, pools and
// coastline of Monaco are all there, with their ids.
#include "geo/error.hpp"
#include "geo/osm_extract.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>
#include <set>

using namespace macchia::geo;
namespace fs = std::filesystem;

namespace {

fs::path monaco() {
  return fs::path(MACCHIA_SOURCE_DIR) / "data_samples/monaco_osm/monaco.osm.pbf";
}

// OGR straight from the file: ids of the features of `layer` whose `key` is set
// (value `value` when given).
std::set<std::int64_t> idsApart(const char* layerName, const char* key, const char* value,
                                const char* idField) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open(monaco().c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  std::set<std::int64_t> ids;
  if (!ds) return ids;
  OGRLayer* l = ds->GetLayerByName(layerName);
  for (auto& f : *l) {
    const int k = f->GetFieldIndex(key);
    if (k < 0 || !f->IsFieldSetAndNotNull(k)) continue;
    if (value && std::string(f->GetFieldAsString(k)) != value) continue;
    // A way the extract's edge cut to a sliver of no area (3 vertices) is no
    // building: the reader drops it.
    const OGRGeometry* g = f->GetGeometryRef();
    if (!g) continue;
    const auto type = wkbFlatten(g->getGeometryType());
    if ((type == wkbMultiPolygon && g->toMultiPolygon()->get_Area() == 0) ||
        (type == wkbPolygon && g->toPolygon()->get_Area() == 0))
      continue;
    const int i = f->GetFieldIndex(idField);
    if (i >= 0 && f->IsFieldSetAndNotNull(i))
      ids.insert(std::strtoll(f->GetFieldAsString(i), nullptr, 10));
  }
  return ids;
}

} // namespace

TEST(OsmExtract, monacosBuildingsHighwaysAndPoolsAreAllRead) {
  const auto t0 = std::chrono::steady_clock::now();
  const OsmExtract x = readOsmExtract(monaco().string(), "osm.path");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::set<std::int64_t> buildings, pools, highways;
  for (const OsmArea& a : x.areas) {
    if (a.tags.get("building") && !a.relation) buildings.insert(a.id);
    if (const auto* l = a.tags.get("leisure"); l && *l == "swimming_pool" && !a.relation)
      pools.insert(a.id);
  }
  std::size_t coastline = 0;
  for (const OsmLine& l : x.lines) {
    if (l.tags.get("highway")) highways.insert(l.id);
    if (const auto* n = l.tags.get("natural"); n && *n == "coastline") ++coastline;
  }
  const auto buildingsApart = idsApart("multipolygons", "building", nullptr, "osm_way_id");
  const auto poolsApart = idsApart("multipolygons", "leisure", "swimming_pool", "osm_way_id");
  const auto highwaysApart = idsApart("lines", "highway", nullptr, "osm_id");
  std::printf("read in %.2f s: %zu areas, %zu lines, %zu nodes; %zu buildings (apart %zu), %zu "
              "pools (%zu), %zu highways (%zu), %zu coastline ways\n",
              took, x.areas.size(), x.lines.size(), x.nodes.size(), buildings.size(),
              buildingsApart.size(), pools.size(), poolsApart.size(), highways.size(),
              highwaysApart.size(), coastline);
  for (const std::int64_t id : buildingsApart)
    if (!buildings.count(id)) std::printf("  building way %lld not read\n", (long long)id);
  EXPECT_EQ(buildings, buildingsApart);
  EXPECT_EQ(pools, poolsApart);
  EXPECT_EQ(highways, highwaysApart);
  EXPECT_GE(buildingsApart.size(), 23000u);
  EXPECT_GE(coastline, 20u);
  // The PBF header's box (PROVENANCE.md).
  EXPECT_NEAR(x.bounds.west, 7.3490, 1e-3);
  EXPECT_NEAR(x.bounds.east, 7.4910, 1e-3);
  EXPECT_NEAR(x.bounds.south, 43.7148, 5e-3);
  EXPECT_NEAR(x.bounds.north, 43.7700, 1e-3);
  // Tags GDAL's own configuration drops are fields of ours.
  bool surface = false;
  for (const OsmLine& l : x.lines)
    surface = surface || l.tags.get("surface");
  EXPECT_TRUE(surface);
}

TEST(OsmExtract, badFilesAreClearErrors) {
  const fs::path dir = fs::path(MACCHIA_TEST_TMP) / "osm_bad";
  fs::create_directories(dir);
  auto error = [&](const fs::path& p) -> std::string {
    try {
      readOsmExtract(p.string(), "osm.path");
    } catch (const macchia::InputError& e) {
      return e.what();
    }
    return "";
  };
  std::ofstream(dir / "junk.osm.pbf") << "not a pbf at all";
  std::ofstream(dir / "empty.osm") << "<?xml version='1.0'?><osm version='0.6'></osm>";
  std::ofstream(dir / "a.txt") << "x";
  EXPECT_NE(error(dir / "junk.osm.pbf").find("junk.osm.pbf"), std::string::npos);
  EXPECT_NE(error(dir / "empty.osm").find("no feature"), std::string::npos);
  EXPECT_NE(error(dir / "a.txt").find("expected an OpenStreetMap extract"), std::string::npos);
  EXPECT_NE(error(dir / "missing.osm.pbf").find("missing.osm.pbf"), std::string::npos);
  EXPECT_NE(error(dir).find("osm"), std::string::npos); // a folder
}
