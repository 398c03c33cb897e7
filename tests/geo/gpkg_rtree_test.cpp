// The GeoPackage point layer's bulk-loaded R-tree: SQLite accepts it as its
// own (rtreecheck), GDAL uses it, a window query finds exactly the points in
// the window, and an edit through GDAL keeps it in step (its triggers).
#include "geo/point_layer.hpp"
#include "geo/raster_source.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>
#include <ogrsf_frmts.h>
#include <random>
#include <set>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
geo::PointLayer randomLayer(std::size_t n, unsigned seed) {
  geo::PointLayer layer;
  layer.name = "pts";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-20000, 20000);
  layer.columns = {{"value", true, "", {}}};
  for (std::size_t i = 0; i < n; ++i) {
    layer.points.push_back({u(rng), u(rng)});
    layer.columns[0].values.push_back(float(i % 1000));
  }
  return layer;
}

// The first column of the first row of a SQLite query through GDAL.
std::string sql(GDALDataset* ds, const std::string& q) {
  OGRLayer* r = ds->ExecuteSQL(q.c_str(), nullptr, "SQLITE");
  EXPECT_TRUE(r) << q;
  if (!r) return "";
  std::unique_ptr<OGRFeature> f(r->GetNextFeature());
  const std::string v = f ? f->GetFieldAsString(0) : "";
  ds->ReleaseResultSet(r);
  return v;
}

std::set<GIntBig> windowFids(OGRLayer* l, double x0, double y0, double x1, double y1) {
  l->SetSpatialFilterRect(x0, y0, x1, y1);
  std::set<GIntBig> out;
  for (auto& f : *l)
    out.insert(f->GetFID());
  l->SetSpatialFilter(nullptr);
  return out;
}
} // namespace

TEST(GpkgRtree, isAValidIndexThatFindsExactlyTheWindowsPoints) {
  const fs::path dir = test::freshDir("gpkg_rtree");
  const geo::LocalFrame frame = geo::LocalFrame::enu(38.0, 15.0);
  for (const std::size_t n : {std::size_t(0), std::size_t(7), std::size_t(30000)}) {
    const geo::PointLayer layer = randomLayer(n, 11 + unsigned(n));
    const fs::path path = dir / ("pts" + std::to_string(n) + ".gpkg");
    geo::writePointGeoPackage(path.string(), layer, frame);
    geo::initGdal();
    std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR));
    ASSERT_TRUE(ds);
    EXPECT_EQ(sql(ds.get(), "SELECT rtreecheck('rtree_pts_geom')"), "ok") << n;
    EXPECT_EQ(sql(ds.get(), "SELECT count(*) FROM rtree_pts_geom"), std::to_string(n));
    EXPECT_EQ(sql(ds.get(), "SELECT HasSpatialIndex('pts', 'geom')"), "1");
    OGRLayer* l = ds->GetLayerByName("pts");
    ASSERT_TRUE(l);
    EXPECT_TRUE(l->TestCapability(OLCFastSpatialFilter));
    // Windows anywhere (some empty, some over everything): what the index
    // returns against every point tested by hand, 1e-5 degrees (1 m) from the edges.
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> lon(14.7, 15.3), lat(37.8, 38.2), size(0.0, 0.2);
    for (int w = 0; w < 25; ++w) {
      const double x0 = lon(rng), y0 = lat(rng), x1 = x0 + size(rng), y1 = y0 + size(rng);
      const std::set<GIntBig> got = windowFids(l, x0, y0, x1, y1);
      std::size_t inside = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const geo::LonLat p = frame.toLonLat(layer.points[i].x, layer.points[i].y);
        const bool in =
            p.lon >= x0 + 1e-5 && p.lon <= x1 - 1e-5 && p.lat >= y0 + 1e-5 && p.lat <= y1 - 1e-5;
        const bool out =
            p.lon < x0 - 1e-5 || p.lon > x1 + 1e-5 || p.lat < y0 - 1e-5 || p.lat > y1 + 1e-5;
        if (in) {
          EXPECT_TRUE(got.count(GIntBig(i + 1))) << "point " << i << " window " << w;
        }
        if (out) {
          EXPECT_FALSE(got.count(GIntBig(i + 1))) << "point " << i << " window " << w;
        }
        inside += in;
      }
      EXPECT_GE(got.size(), inside);
    }
  }
}

TEST(GpkgRtree, editsThroughGdalKeepTheIndexInStep) {
  const fs::path dir = test::freshDir("gpkg_rtree_edit");
  const fs::path path = dir / "pts.gpkg";
  const geo::LocalFrame frame = geo::LocalFrame::enu(38.0, 15.0);
  geo::writePointGeoPackage(path.string(), randomLayer(500, 3), frame);
  geo::initGdal();
  std::unique_ptr<GDALDataset> ds(GDALDataset::Open(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_UPDATE));
  ASSERT_TRUE(ds);
  OGRLayer* l = ds->GetLayerByName("pts");
  ASSERT_TRUE(l);
  // A new point far from the rest, a moved one and a deleted one.
  OGRFeature add(l->GetLayerDefn());
  OGRPoint far(16.5, 39.5);
  add.SetGeometry(&far);
  ASSERT_EQ(l->CreateFeature(&add), OGRERR_NONE);
  std::unique_ptr<OGRFeature> moved(l->GetFeature(10));
  ASSERT_TRUE(moved);
  OGRPoint there(16.0, 39.0);
  moved->SetGeometry(&there);
  ASSERT_EQ(l->SetFeature(moved.get()), OGRERR_NONE);
  ASSERT_EQ(l->DeleteFeature(20), OGRERR_NONE);
  EXPECT_EQ(sql(ds.get(), "SELECT rtreecheck('rtree_pts_geom')"), "ok");
  EXPECT_EQ(sql(ds.get(), "SELECT count(*) FROM rtree_pts_geom"), "500");
  EXPECT_EQ(windowFids(l, 15.9, 38.9, 16.6, 39.6), (std::set<GIntBig>{10, add.GetFID()}));
  EXPECT_EQ(sql(ds.get(), "SELECT count(*) FROM rtree_pts_geom WHERE id = 20"), "0");
}
