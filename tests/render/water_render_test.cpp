// Water as the renderer draws it (issue 35): the sea's edge follows the
// sub-pixel coast, coarse terrain LODs never cover water from afar, lakes at
// their level. The water pass's own mask is the frame's alpha
// (Renderer::markWater). Label "gl".
#include "bundle/camera.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

const bundle::SceneBundle& sample() {
  static const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  return b;
}

using Frame = render::RenderedImage;

Frame draw(const bundle::SceneBundle& s, const bundle::CameraPose& pose, int w, int h,
           double pixelError) {
  return render::renderWater(s, pose, w, h, pixelError);
}

void save(const Frame& f, const std::string& name) {
  io::writeImage((test::freshDir("water_render_" + name) / (name + ".png")).string(),
                 io::Image8{f.width, f.height, 3, f.rgb});
}

bundle::CameraPose nadirOver(double x, double y, double z, double fovDeg) {
  bundle::CameraPose p;
  p.position = {x, y, z};
  p.headingDeg = 0;
  p.pitchDeg = -90;
  p.fovDeg = fovDeg;
  return p;
}

// The coast.geojson coastline as local segments.
std::vector<std::array<geo::LocalXY, 2>> coastline(const bundle::SceneBundle& s) {
  GDALAllRegister();
  std::unique_ptr<GDALDataset> ds(
      GDALDataset::Open((s.dir / "coast.geojson").c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY));
  EXPECT_TRUE(ds);
  std::vector<std::array<geo::LocalXY, 2>> out;
  if (!ds) return out;
  for (auto& f : *ds->GetLayer(0)) {
    if (std::string(f->GetFieldAsString("kind")) != "coastline") continue;
    const OGRGeometry* g = f->GetGeometryRef();
    const auto* m = g->toMultiLineString();
    for (const OGRLineString* l : *m)
      for (int i = 1; i < l->getNumPoints(); ++i)
        out.push_back({s.frame.toLocal(l->getY(i - 1), l->getX(i - 1)),
                       s.frame.toLocal(l->getY(i), l->getX(i))});
  }
  return out;
}

double distanceToSegments(const geo::LocalXY& p,
                          const std::vector<std::array<geo::LocalXY, 2>>& segs) {
  double best = 1e300;
  for (const auto& [a, b] : segs) {
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0;
    best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
  }
  return best;
}

} // namespace

// From 12 km straight above the frame origin, the coarse LODs the renderer
// picks must keep the port's thin breakwaters or drop them under the water,
// never bridge them over the basins: outside a one-pixel band along the
// shore, every pixel that is water with every tile at LOD 0 is water in the
// normal frame too.
TEST(WaterRender, fromAfarCoarseTerrainNeverCoversWater) {
  const auto& s = sample();
  const auto pose = nadirOver(0, 0, 12000, 30);
  const int n = 512;
  const Frame fine = draw(s, pose, n, n, 0.0);
  const Frame far = draw(s, pose, n, n, 1.5);
  save(far, "far");
  std::size_t water = 0, lost = 0;
  for (int y = 1; y + 1 < n; ++y)
    for (int x = 1; x + 1 < n; ++x) {
      const bool w = fine.water[std::size_t(y) * n + x] >= 0.5f;
      bool band = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          band = band || (fine.water[std::size_t(y + dy) * n + x + dx] >= 0.5f) != w;
      if (!w || band) continue;
      ++water;
      lost += far.water[std::size_t(y) * n + x] < 0.5f;
    }
  EXPECT_GT(water, std::size_t(n * n / 5)); // the bay and the open sea are in view
  EXPECT_EQ(lost, 0u) << "of " << water << " water pixels (far.png)";
}

// Close up over the port (4.5 pixels a 30 m cell), the edge of the water the
// sea pass draws follows the shoreline of coast.geojson, not the cells'
// staircase: within 0.15 of a cell at the 90th percentile.
TEST(WaterRender, theSeasEdgeFollowsTheSubPixelCoast) {
  const auto& s = sample();
  const geo::LocalXY port = s.frame.toLocal(32.8185, 34.9985);
  const int n = 512;
  const double cell = s.grid.cellM, pxM = cell / 4.5, fov = 30;
  const double height = 0.5 * n * pxM / std::tan(fov * M_PI / 360.0);
  const auto pose = nadirOver(port.x, port.y, s.seaLevelM + height, fov);
  const Frame f = draw(s, pose, n, n, 0.0);
  save(f, "port");
  // Pixel -> the water's surface, through the renderer's own matrices.
  const glm::dmat4 inv =
      glm::inverse(bundle::projectionMatrix(pose, 1.0, 0.5) * bundle::viewMatrix(s, pose));
  auto onWater = [&](double px, double py) {
    const double nx = px / n * 2 - 1, ny = 1 - py / n * 2;
    glm::dvec4 a = inv * glm::dvec4(nx, ny, 1.0, 1.0), b = inv * glm::dvec4(nx, ny, 0.5, 1.0);
    a /= a.w, b /= b.w;
    const double t = (s.seaLevelM - a.z) / (b.z - a.z);
    return geo::LocalXY{a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
  };
  const auto segs = coastline(s);
  ASSERT_FALSE(segs.empty());
  std::vector<std::array<geo::LocalXY, 2>> near;
  for (const auto& sg : segs)
    if (std::abs(sg[0].x - port.x) < 0.6 * n * pxM && std::abs(sg[0].y - port.y) < 0.6 * n * pxM)
      near.push_back(sg);
  // The mask's 0.5 crossings between pixel centres, away from the frame's border.
  std::vector<double> d;
  auto at = [&](int x, int y) { return double(f.water[std::size_t(y) * n + x]) - 0.5; };
  for (int y = 4; y < n - 4; ++y)
    for (int x = 4; x < n - 4; ++x)
      for (const auto& [dx, dy] : {std::pair{1, 0}, {0, 1}}) {
        const double a = at(x, y), b = at(x + dx, y + dy);
        if ((a < 0) == (b < 0)) continue;
        const double t = a / (a - b);
        d.push_back(distanceToSegments(onWater(x + 0.5 + t * dx, y + 0.5 + t * dy), near));
      }
  ASSERT_GT(d.size(), 500u) << "no shore in view (port.png)";
  std::sort(d.begin(), d.end());
  const double median = d[d.size() / 2], p90 = d[d.size() * 9 / 10];
  std::printf("water edge to coast.geojson: %zu points, median %.2f m, p90 %.2f m (cell %.0f m)\n",
              d.size(), median, p90, cell);
  EXPECT_LE(p90, 0.15 * cell);
}

// A lake is drawn at its own level: the Sea of Galilee, built from the
// sample's SRTM tiles (DEM only, 90 m), seen from above is water at -216 m.
TEST(WaterRender, aLakeIsDrawnAtItsOwnLevel) {
  const fs::path dir = test::freshDir("water_render_lake");
  const fs::path t = test::sampleDir() / "srtm3_tiles";
  test::writeFile(dir / "scene.toml", "[scene]\npreset = \"none\"\n[dem]\npaths = [\"" + (t / "N32E035.hgt").string() +
                                          "\"]\n[frame]\ncell_m = 90\nextent_lonlat = [35.45, "
                                          "32.65, 35.75, 32.95]\n");
  const auto r = test::runMacchia(
      {"build", (dir / "scene.toml").string(), "-o", (dir / "out").string(), "--no-cache", "-q"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const bundle::SceneBundle s = bundle::openBundle(dir / "out");
  ASSERT_EQ(s.lakes.size(), 1u);
  EXPECT_NEAR(s.lakes[0].levelM, -216.0, 1.0);
  const geo::LocalXY centre = s.frame.toLocal(32.82, 35.59);
  const auto pose = nadirOver(centre.x, centre.y, 2000, 40);
  const int n = 128;
  render::OffscreenContext ctx;
  render::Renderer rr(s);
  rr.markWater = true;
  render::RenderTarget target(n, n, 4);
  target.bind();
  rr.draw(pose, n, n);
  const std::string rgba = target.readPixels();
  const std::vector<float> depth = target.readDepth();
  const glm::dmat4 inv =
      glm::inverse(bundle::projectionMatrix(pose, 1.0, 0.5) * bundle::viewMatrix(s, pose));
  std::size_t water = 0;
  for (int y = n / 4; y < 3 * n / 4; ++y)
    for (int x = n / 4; x < 3 * n / 4; ++x) {
      const std::size_t i = std::size_t(y) * n + x;
      water += std::uint8_t(rgba[4 * i + 3]) < 128;
      // The drawn surface's height: the pixel unprojected at its depth.
      glm::dvec4 p = inv * glm::dvec4((x + 0.5) / n * 2 - 1, 1 - (y + 0.5) / n * 2, depth[i], 1.0);
      p /= p.w;
      ASSERT_NEAR(p.z, -216.0, 1.0) << x << "," << y;
    }
  EXPECT_EQ(water, std::size_t(n * n / 4));
}
