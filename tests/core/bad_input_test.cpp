// Each bad input: exit 2, one line naming the file or key and what was
// expected, and no output folder left behind.
#include "support/test_support.hpp"

#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
struct Case {
  std::string name;
  std::string toml;
  std::string expected; // a part of the message
};

std::string s(const char* f) {
  return (test::sampleDir() / f).string();
}
const std::string kTiles = "paths = [\"" + s("srtm3_tiles/N32E034.hgt") + "\", \"" +
                           s("srtm3_tiles/N32E035.hgt") + "\"]\n";

void expectCleanFailure(const Case& c) {
  const fs::path dir = test::freshDir("bad_" + c.name);
  const bool needsClasses = c.toml.find("[image]") != std::string::npos;
  test::writeFile(dir / "scene.toml", c.toml + (needsClasses ? test::kMinimalClasses : ""));
  const fs::path out = dir / "out";
  const auto r = test::runMacchia({"build", (dir / "scene.toml").string(), "-o", out.string()});
  EXPECT_EQ(r.exitCode, 2) << c.name << ": " << r.err;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << c.name << ": got " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
  EXPECT_FALSE(fs::exists(out)) << c.name;
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << c.name;
}
} // namespace

TEST(BadInput, missingDemFile) {
  expectCleanFailure(
      {"missing", "[dem]\npath = \"nowhere/N00E000.hgt\"\n", "dem: file not found: "});
}

TEST(BadInput, fileThatIsNotARaster) {
  const fs::path dir = test::freshDir("bad_notraster_src");
  test::writeFile(dir / "junk.tif", "this is not a TIFF");
  expectCleanFailure({"notraster", "[dem]\npath = \"" + (dir / "junk.tif").string() + "\"\n",
                      "cannot open " + (dir / "junk.tif").string() + " as a raster"});
}

TEST(BadInput, imageWithTheWrongBandCount) {
  expectCleanFailure({"bands",
                      "[dem]\n" + kTiles + "[image]\npath = \"" + s("dem_srtm3_wgs84.tif") + "\"\n",
                      "image.path: expected an RGB image with at least 3 bands (image.bands asks "
                      "for band 2), but"});
}

TEST(BadInput, floatImageWithoutValueRange) {
  expectCleanFailure(
      {"float",
       "[dem]\n" + kTiles + "[image]\npath = \"" + s("landsat8_sr_reflectance.tif") + "\"\n",
       "image.value_range:"});
}

TEST(BadInput, rasterWithoutGeoreferencing) {
  expectCleanFailure(
      {"nogeo", "[dem]\n" + kTiles + "[image]\npath = \"" + s("preview_landsat8_rgb.png") + "\"\n",
       "has no georeferencing"});
}

TEST(BadInput, demAndImageThatDoNotOverlapPrintBothExtents) {
  expectCleanFailure({"overlap",
                      "[dem]\npath = \"" + s("srtm3_tiles/N32E035.hgt") + "\"\n[image]\npath = \"" +
                          s("landsat8_rgb.tif") + "\"\nbounds_lonlat = [10, 40, 10.1, 40.1]\n",
                      "do not overlap: DEM lon 34.999583..36.000417, lat 31.999583..33.000417; "
                      "image lon 10.000000..10.100000, lat 40.000000..40.100000"});
}

TEST(BadInput, gridOverTheSizeLimit) {
  expectCleanFailure({"limit", "[dem]\n" + kTiles + "[frame]\ncell_m = 1\n",
                      "limits.max_cells: the scene grid would be"});
}

TEST(BadInput, allNodataDem) {
  const fs::path dir = test::freshDir("bad_nodata_src");
  // A georeferenced ASCII grid whose every cell is nodata.
  std::string asc =
      "ncols 20\nnrows 20\nxllcorner 34.9\nyllcorner 32.7\ncellsize 0.01\nNODATA_value -9999\n";
  for (int r = 0; r < 20; ++r) {
    for (int c = 0; c < 20; ++c)
      asc += "-9999 ";
    asc += "\n";
  }
  test::writeFile(dir / "empty.asc", asc);
  expectCleanFailure(
      {"allnodata", "[dem]\npath = \"" + (dir / "empty.asc").string() + "\"\ncrs = \"EPSG:4326\"\n",
       "no valid value inside the scene extent (all nodata)"});
}

TEST(BadInput, extentOutsideTheDem) {
  expectCleanFailure({"extent",
                      "[dem]\npath = \"" + s("dem_srtm3_wgs84.tif") +
                          "\"\n[frame]\nextent_lonlat = [34.5, 32.5, 35.0, 33.0]\n",
                      "frame.extent_lonlat: lon 34.500000..35.000000, lat 32.500000..33.000000 "
                      "reaches outside the DEM"});
}

TEST(BadInput, unknownSceneKey) {
  expectCleanFailure({"key", "[dem]\n" + kTiles + "resampling = \"bilinear\"\nfoo = 1\n",
                      "scene.toml:4 dem.foo: unknown key"});
}

TEST(BadInput, missingSceneFile) {
  const auto r = test::runMacchia({"build", "/nonexistent/scene.toml", "-o", "/tmp/never"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("scene: file not found: /nonexistent/scene.toml"), std::string::npos);
  EXPECT_FALSE(fs::exists("/tmp/never"));
}

TEST(BadInput, momentsWithoutAZoneOrNotAMomentAreRefusedAtTheirKey) {
  expectCleanFailure({"acquired",
                      "[dem]\n" + kTiles + "[image]\npath = \"" + s("landsat8_rgb.tif") +
                          "\"\nacquired = \"2020-06-05T08:12\"\n",
                      "image.acquired: expected an ISO 8601 date and time with its zone"});
  expectCleanFailure({"datetime",
                      "[dem]\n" + kTiles + "[light]\ndatetime = \"2020-02-30T10:00Z\"\n",
                      "light.datetime: expected an ISO 8601 date and time with its zone"});
  expectCleanFailure({"lightkey", "[dem]\n" + kTiles + "[light]\nsun = 3\n", "light.sun"});
}
