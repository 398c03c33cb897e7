// OpenStreetMap's buildings as the renderer draws them (issue 37): seen from
// straight above, central Monaco shows a building (a surface standing over the
// terrain) at >= 95 % of the extract's building centroids (read apart, with
// OGR straight from the file).
#include "bundle/camera.hpp"
#include "render/gl_context.hpp"
#include "render/gl_util.hpp"
#include "render/renderer.hpp"
#include "support/osm_support.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogrsf_frmts.h>

using namespace macchia;

TEST(OsmRender, aNadirViewShowsABuildingAtTheExtractsBuildingCentroids) {
  const bundle::SceneBundle s = bundle::openBundle(test::monacoBundle());
  ASSERT_FALSE(s.footprints.empty());
  // The centroids, in the frame.
  const std::unique_ptr<GDALDataset> ds = test::openExtract(test::monacoExtract());
  CPLPushErrorHandler(CPLQuietErrorHandler);
  std::vector<geo::LocalXY> centres;
  for (auto& f : *ds->GetLayerByName("multipolygons")) {
    const int k = f->GetFieldIndex("building");
    if (k < 0 || !f->IsFieldSetAndNotNull(k)) continue;
    OGRPoint c;
    if (f->GetGeometryRef()->Centroid(&c) != OGRERR_NONE) continue;
    centres.push_back(s.frame.toLocal(c.getY(), c.getX()));
  }
  CPLPopErrorHandler();
  // Monaco and its neighbours (the Rock, La Condamine, Monte Carlo, Cap
  // d'Ail, Beausoleil) in 3 x 3 views of 1 km at 1 m a pixel: 30° wide from
  // 1866 m over the ground.
  constexpr int kSize = 1024;
  const geo::LocalXY centre = s.frame.toLocal(43.7365, 7.4215);
  render::OffscreenContext ctx;
  render::Renderer renderer(s);
  render::RenderTarget target(kSize, kSize, 1);
  std::size_t seen = 0, built = 0;
  for (int view = 0; view < 9; ++view) {
    bundle::CameraPose p;
    p.position = {centre.x + (view % 3 - 1) * 1000.0, centre.y + (view / 3 - 1) * 1000.0,
                  1866.0 + 60.0};
    p.pitchDeg = -90, p.fovDeg = 30;
    target.bind();
    renderer.draw(p, kSize, kSize);
    const std::vector<float> depth = target.readDepth();
    const glm::dmat4 vp = bundle::projectionMatrix(p, 1.0, 0.5) * bundle::viewMatrix(s, p);
    for (const geo::LocalXY& c : centres) {
      // Each centroid in the view it is nearest the middle of, inside the inner 90 %.
      if (std::abs(c.x - p.position.x) > 450 || std::abs(c.y - p.position.y) > 450) continue;
      const double ground = geo::sampleBilinear(s.elevationM, c.x, c.y);
      if (!std::isfinite(ground)) continue;
      const glm::dvec4 q = vp * glm::dvec4(c.x, c.y, ground, 1.0);
      const int px = int(std::floor((q.x / q.w * 0.5 + 0.5) * kSize)),
                py = int(std::floor((0.5 - q.y / q.w * 0.5) * kSize));
      if (px < 0 || py < 0 || px >= kSize || py >= kSize) continue;
      const float d = depth[std::size_t(py) * kSize + px];
      ++seen;
      if (d == render::kSkyDepth) continue;
      const double z = p.position.z - 0.5 / double(d); // reversed depth: near / distance
      built += z > ground + 2.0;
    }
  }
  std::printf("building centroids in the views %zu, a building drawn at %zu (%.2f %%)\n", seen,
              built, 100.0 * double(built) / double(seen));
  EXPECT_GT(seen, 4000u);
  EXPECT_GE(double(built), 0.95 * double(seen));
}
