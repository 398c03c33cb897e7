#include "geo/error.hpp"
#include "scene/scene.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

namespace {
std::string errorOf(const std::string& toml) {
  return test::sceneErrorOf(toml, "scene_file");
}
} // namespace

TEST(SceneFile, sampleSceneParsesWithPathsRelativeToTheFile) {
  const Scene s = loadScene(test::sampleScene());
  ASSERT_TRUE(s.georeference.dem);
  ASSERT_TRUE(s.georeference.image);
  EXPECT_EQ(s.georeference.dem->paths.size(), 2u);
  EXPECT_TRUE(fs::exists(s.georeference.dem->paths[0]));
  EXPECT_EQ(s.georeference.dem->pathsAsWritten[0], "srtm3_tiles/N32E034.hgt");
  EXPECT_EQ(s.seed, 20160527u);
}

TEST(SceneFile, unknownKeyIsAnErrorWithFileLineAndKeyPath) {
  const std::string e = errorOf("[dem]\npath = \"x.tif\"\n\n[frame]\ncell_m = 30\ncel_size = 3\n");
  EXPECT_NE(e.find("s.toml:6 frame.cel_size: unknown key"), std::string::npos) << e;
}

TEST(SceneFile, wrongTypeIsAnErrorWithFileLineAndKeyPath) {
  const std::string e = errorOf("[dem]\npath = \"x.tif\"\n[frame]\ncell_m = \"thirty\"\n");
  EXPECT_NE(e.find("s.toml:4 frame.cell_m: expected a number, got a string"), std::string::npos)
      << e;
}

TEST(SceneFile, unknownTopLevelTableIsAnError) {
  const std::string e = errorOf("[dem]\npath = \"x.tif\"\n[texturez]\na = 1\n");
  EXPECT_NE(e.find("s.toml:3 texturez: unknown key"), std::string::npos) << e;
}

TEST(SceneFile, sceneWithoutTerrainIsAnError) {
  const std::string e = errorOf("[scene]\nname = \"x\"\n");
  EXPECT_NE(e.find("needs a [dem] table"), std::string::npos) << e;
}

TEST(SceneFile, invalidValuesNameTheirKey) {
  EXPECT_NE(errorOf("[dem]\npath = \"x.tif\"\n[frame]\ncell_m = -3\n")
                .find("frame.cell_m: expected a number in 0.01..100000, got -3"),
            std::string::npos);
  EXPECT_NE(errorOf("[dem]\npath = \"x.tif\"\n[frame]\nprojection = \"mercator\"\n")
                .find("frame.projection: expected one of \"enu\", \"utm\""),
            std::string::npos);
  EXPECT_NE(errorOf("[dem]\npath = \"x.tif\"\n[frame]\nextent_lonlat = [35, 32, 34, 33]\n")
                .find("frame.extent_lonlat: expected [west, south, east, north] with west < east"),
            std::string::npos);
  EXPECT_NE(errorOf("[dem]\npath = \"x.tif\"\n[image]\npath = \"y.tif\"\nbands = [1, 2]\n")
                .find("image.bands: expected an array of 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(errorOf("this is = not toml =").find("TOML syntax error"), std::string::npos);
  for (const char* n : {"0", "-5", "200001"})
    EXPECT_NE(errorOf(std::string("[dem]\npath = \"x.tif\"\n[output]\nscene_glb_plant_nodes = ") +
                      n + "\n")
                  .find("output.scene_glb_plant_nodes: expected an integer in 1..200000"),
              std::string::npos)
        << n;
  EXPECT_NE(errorOf("[dem]\npath = \"x.tif\"\n[output]\nscene_glb_plants = \"all\"\n")
                .find("output.scene_glb_plants: expected one of \"instanced\", \"nodes\""),
            std::string::npos);
}
