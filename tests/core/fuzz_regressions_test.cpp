// Inputs the fuzz targets (tests/fuzz, scripts/fuzz) found crashing, kept as
// tests: each now gets its clean answer.
#include "bundle/bundle.hpp"
#include "cache/stage_codec.hpp"
#include "geo/error.hpp"
#include "geo/raster_source.hpp"
#include "geo/warp.hpp"
#include "io/image_file.hpp"
#include "scene/scene.hpp"
#include "stages/coastline.hpp"
#include "stages/dem_nodata.hpp"
#include "stages/georeference.hpp"
#include "stages/meshing.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <stdexcept>

using namespace macchia;

namespace {
std::vector<char> bytes(std::initializer_list<unsigned char> b) {
  return std::vector<char>(b.begin(), b.end());
}
} // namespace

// fuzz_cache: an entry whose first count reads 2^56 (eight bytes) asked the
// allocator for 2^62 bytes of textures. Every count is now checked against what
// the entry still holds.
TEST(FuzzRegressions, aCacheEntryCountBeyondItsBytesIsATruncatedEntry) {
  const auto b = bytes({0, 0, 0, 0, 0, 0, 0, 1});
  EXPECT_THROW(cache::decodeTexturing(b), std::runtime_error);
  EXPECT_THROW(cache::decodeMeshing(b), std::runtime_error);
  EXPECT_THROW(cache::decodeCoast(b), std::runtime_error);
  EXPECT_THROW(cache::decodeScattering(b), std::runtime_error);
  EXPECT_THROW(cache::decodeGeoreferenced(b), std::runtime_error);
  EXPECT_THROW(cache::decodeClassification(b, ClassifyOptions{}), std::runtime_error);
}

// fuzz_raster: a 24 x 6144 GeoTIFF of nodata (a 26 x 6323 grid, 99.7 % holes)
// kept GDAL's inverse-distance fill busy past 20 s. Large holes now take the
// push-pull pyramid: every cell filled, within the range of the valid ones.
TEST(FuzzRegressions, aGridOfMostlyHolesIsFilledByThePyramid) {
  geo::Grid<float> g(geo::GridSpec{26, 6323, 0, 6323 * 535.0, 535.0},
                     std::numeric_limits<float>::quiet_NaN());
  for (int r = 0; r < g.height(); r += 97)
    g(r % 26, r) = float(r % 500);
  g(0, 0) = -50.0f;
  const std::size_t filled = geo::fillHoles(g, "test");
  EXPECT_GT(filled, g.values().size() * 9 / 10);
  for (float v : g.values()) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, -50.0f);
    ASSERT_LE(v, 499.0f);
  }
}

// fuzz_bundle: a splat map whose PNG header claims far more pixels than the
// bundle's splat grid was decoded whole (a gigabyte, past 20 s). Sizes are
// now checked from the header against report.json first.
TEST(FuzzRegressions, aBundleImageOfTheWrongSizeIsRefusedBeforeDecoding) {
  namespace fs = std::filesystem;
  const fs::path dir = test::freshDir("fuzz_bundle_png") / "b";
  fs::copy(test::sampleBundle(), dir, fs::copy_options::recursive);
  const io::Image8 big{2000, 1500, 4, std::vector<std::uint8_t>(2000 * 1500 * 4, 9)};
  io::writeImage((dir / "splat_0.png").string(), big);
  try {
    (void)bundle::loadBundle(dir);
    ADD_FAILURE() << "read a splat map of the wrong size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("splat_0.png is 2000 x 1500 pixels"), std::string::npos)
        << e.what();
  }
}

// fuzz_raster: a 12 x 24 geographic GeoTIFF whose pixels are 553 m wide and
// 219 km tall. Its first read at twice the grid's resolution left a window
// one pixel wide, which cannot get coarser: the warp recursed until the stack
// overflowed. Then its 55 km cells under 1 km mesh tiles made 270,000 tiles
// and a 1.1 GB terrain.glb. Now the warp decimates once and tiles hold at
// least 16 cells a side.
TEST(FuzzRegressions, aRasterOfVeryTallPixelsWarpsOnceAndMeshesIntoFewTiles) {
  const auto dir = test::freshDir("tall_pixels");
  test::writeFile(
      dir / "s.toml",
      "[scene]\nname = \"r\"\nseed = 1\n[dem]\npath = \"" +
          (test::sourceDir() / "tests/fuzz/regressions/fuzz_raster-tall-anisotropic-pixels.tif")
              .string() +
          "\"\n[limits]\nmax_cells = 200000\n");
  const Scene scene = loadScene(dir / "s.toml");
  Georeferencer g(scene.georeference);
  Georeferenced geo = g.run();
  resolveDem(scene.dem, geo, std::nullopt);
  ASSERT_GT(geo.elevationM.spec().cells(), 50u); // 1 x 94 cells of 54.6 km
  const classify::Coast coast = reconstructCoastline(scene.sea, geo, std::nullopt);
  const Meshing m = meshTerrain(scene.mesh, geo, coast);
  const double cell = geo.elevationM.spec().cellM;
  EXPECT_GE(m.mesh.tileM, 16.0 * cell);
  EXPECT_LE(m.mesh.tiles.size(), 16u); // was 270,702
}

// fuzz_raster: a GeoTIFF whose pixels are 0 wide (a geotransform that only
// just inverts) put the scene box 1e300 pixels away: an int cast overflowed
// (UBSan). Such a raster is now refused when it opens; box-to-pixel
// conversions clamp as doubles.
TEST(FuzzRegressions, aRasterOfZeroWidthPixelsIsRefusedByName) {
  const auto file = test::sourceDir() / "tests/fuzz/regressions/fuzz_raster-zero-width-pixels.tif";
  try {
    geo::SourceOptions o;
    o.what = "regression dem";
    geo::RasterSource::open(file.string(), o);
    ADD_FAILURE() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate geotransform"), std::string::npos) << e.what();
  }
}
