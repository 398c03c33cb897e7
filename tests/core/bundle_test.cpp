// The bundle read back region by region, and the one terrain surface it stands on.
#include "bundle/bundle.hpp"
#include "bundle/camera.hpp"
#include "bundle/camera_clearance.hpp"
#include "geo/error.hpp"
#include "scatter/cover_files.hpp"
#include "support/test_support.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <gtest/gtest.h>
#include <optional>

namespace fs = std::filesystem;

using namespace macchia;

TEST(BundleReader, regionsTogetherHoldTheWholeBundle) {
  const bundle::BundleReader reader(test::sampleBundle());
  const bundle::SceneBundle all = bundle::loadBundle(test::sampleBundle());
  ASSERT_TRUE(reader.hasCover());
  ASSERT_GT(reader.regions().count(), 100);
  std::size_t plants = 0, grass = 0;
  for (int r = 0; r < reader.regions().count(); ++r) {
    const auto p = reader.plants(r);
    for (const auto& row : p)
      ASSERT_EQ(reader.regions().indexOf(row.x, row.y), r);
    plants += p.size();
    grass += reader.grass(r).size();
  }
  EXPECT_EQ(plants, all.plants.size());
  EXPECT_EQ(grass, all.grass.total());
  // Every terrain tile on its own, as loadBundle has it.
  ASSERT_FALSE(all.tiles.empty());
  for (const auto& t : all.tiles) {
    const auto one = reader.terrainTile(t.col, t.row);
    ASSERT_TRUE(one) << t.col << "," << t.row;
    EXPECT_EQ(one->lods.size(), t.lods.size());
    EXPECT_EQ(one->lods[0].indices, t.lods[0].indices);
  }
  EXPECT_FALSE(reader.terrainTile(-1, -1));
}

// plants.csv's z_m is where the renderer draws the plant: on LOD 0 of the
// terrain tiles, not on the DEM they simplify; cameras stand on the same surface.
TEST(TerrainSurface, plantsAndCamerasStandOnTheDrawnTerrain) {
  const bundle::SceneBundle b = bundle::loadBundle(test::sampleBundle());
  const geo::TerrainSurface& ground = b.surface();
  ASSERT_FALSE(b.plants.empty());
  double offDem = 0;
  for (std::size_t i = 0; i < b.plants.size(); i += 97) {
    const auto& p = b.plants[i];
    ASSERT_NEAR(p.z, ground.terrainM(p.x, p.y), 2e-3) << p.species << " at " << p.x << "," << p.y;
    offDem = std::max(offDem, std::abs(p.z - geo::sampleBilinear(b.elevationM, p.x, p.y)));
  }
  EXPECT_GT(offDem, 0.01); // the mesh is not the DEM: the difference is real
  bundle::CameraRequest r;
  r.lat = 32.8070, r.lon = 34.9832, r.aglM = 1.7;
  const bundle::CameraPose pose = bundle::resolveCamera(b, r);
  EXPECT_NEAR(pose.position.z - ground.groundM(pose.position.x, pose.position.y), 1.7, 1e-9);
}

// Straight down (pitch -90) is exactly nadir, with the heading at the top of the
// image: the point under the camera is the image centre (it was 21 m off at 12 km,
// when the pitch was clamped to -89.9 for lookAt's sake), and views just off the
// vertical turn smoothly into it.
TEST(Camera, pitchMinusNinetyLooksStraightDownWithTheHeadingUp) {
  const bundle::SceneBundle b = bundle::loadBundle(test::sampleBundle());
  for (const double heading : {0.0, 90.0, 217.0}) {
    bundle::CameraPose p;
    p.position = {120.0, -340.0, 12000.0};
    p.headingDeg = heading, p.pitchDeg = -90, p.fovDeg = 30;
    const glm::dmat4 vp = bundle::projectionMatrix(p, 1.0, 0.5) * bundle::viewMatrix(b, p);
    auto ndc = [&](glm::dvec3 w) {
      const glm::dvec4 c = vp * glm::dvec4(w, 1.0);
      return glm::dvec2(c.x / c.w, c.y / c.w);
    };
    const glm::dvec2 centre = ndc({p.position.x, p.position.y, 50.0});
    EXPECT_NEAR(centre.x, 0.0, 1e-9) << heading;
    EXPECT_NEAR(centre.y, 0.0, 1e-9) << heading;
    bundle::CameraPose level = p;
    level.pitchDeg = 0;
    const glm::dvec3 ahead = bundle::forwardOf(b, level);
    const glm::dvec2 top = ndc(glm::dvec3(p.position.x, p.position.y, 50.0) + 1000.0 * ahead);
    EXPECT_NEAR(top.x, 0.0, 1e-9) << heading;
    EXPECT_GT(top.y, 0.3) << heading; // up the image
    bundle::CameraPose near = p;
    near.pitchDeg = -89.99;
    const glm::dmat4 vpNear =
        bundle::projectionMatrix(near, 1.0, 0.5) * bundle::viewMatrix(b, near);
    const glm::dvec4 c = vpNear * glm::dvec4(p.position.x, p.position.y, 50.0, 1.0);
    EXPECT_LT(glm::length(glm::dvec2(c.x / c.w, c.y / c.w)), 0.01) << heading;
    // Past the vertical (a walk's pitch plus its slope) is straight down, not over.
    bundle::CameraPose over = p;
    over.pitchDeg = -130;
    const glm::dmat4 a = bundle::viewMatrix(b, over), z = bundle::viewMatrix(b, p);
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(a[i][k], z[i][k], 1e-9) << heading;
  }
}

// plants.bin and grass.bin as a stranger may hand them over: every header,
// index or size that does not hold is a clear error naming the file, never a
// read past the end or an allocation the file cannot back.
TEST(BundleReader, brokenCoverFilesAreClearErrors) {
  const fs::path dir = test::freshDir("broken_cover");
  const std::string plants = test::readFile(test::sampleBundle() / "plants.bin");
  const std::string grass = test::readFile(test::sampleBundle() / "grass.bin");
  auto expectError = [&](const std::string& bytes, bool isPlants, const std::string& expected) {
    const fs::path f = dir / (isPlants ? "plants.bin" : "grass.bin");
    test::writeFile(f, bytes);
    try {
      (void)(isPlants ? scatter::openPlantsFile(f.string()) : scatter::openGrassFile(f.string()));
      ADD_FAILURE() << "no error for " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  expectError(plants.substr(0, 5), true, "truncated");
  expectError("MACGRASS" + plants.substr(8), true, "wrong magic");
  expectError(grass.substr(0, 8) + std::string("\x07\0\0\0", 4) + grass.substr(12), false,
              "unsupported version");
  expectError(plants.substr(0, plants.size() - 16), true, "bytes of records");
  expectError(plants + "extra", true, "bytes of records");
  std::string huge = grass;
  const std::int32_t cols = 1 << 30;
  std::memcpy(huge.data() + 8 + 4 + 4 + 24, &cols, 4); // cols after magic, version, size, 3 f64
  expectError(huge, false, "do not fit in the file");
  std::string nan = plants;
  const double bad = std::nan("");
  std::memcpy(nan.data() + 16, &bad, 8);
  expectError(nan, true, "bad region grid");
  // The reader as a whole names the file too.
  const auto good = scatter::openPlantsFile((test::sampleBundle() / "plants.bin").string());
  EXPECT_GT(good->total(), 50000u);
}

// The eye is kept out of plants: out of a bush by a short lift, out of a
// tree's crown sideways at the same height above the ground, and an eye
// already clear stays where it is. render says what it did.
TEST(CameraClearance, theEyeLeavesBushesAndCrownsAndSaysSo) {
  const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  ASSERT_TRUE(b.cover && b.cover->hasCover());
  const auto& rg = b.cover->regions();
  std::optional<scatter::PlacedPlant> bush, tree;
  for (int r = 0; r < rg.count() && (!bush || !tree); ++r) {
    for (const auto& p : b.cover->plants(r)) {
      const auto kind = b.species.at(std::size_t(p.species)).def.kind;
      if (!bush && kind == scatter::SpeciesKind::Shrub && p.heightM > 1.2 && p.heightM < 2.5 &&
          p.radiusM > 0.5)
        bush = p;
      if (!tree && kind == scatter::SpeciesKind::Tree && p.heightM > 5 && p.radiusM > 1) tree = p;
    }
  }
  ASSERT_TRUE(bush && tree);
  const auto& ground = b.surface();

  const glm::dvec3 inBush(bush->x + 0.2, bush->y, bush->z + 0.5 * bush->heightM);
  const bundle::Clearance a = bundle::clearOfPlants(b, inBush);
  EXPECT_GT(a.liftedM + a.movedM, 0.1);
  EXPECT_FALSE(a.note.empty());
  EXPECT_GE(a.position.z, bush->z + bush->heightM - 0.05); // over its top (or beside it)
  const bundle::Clearance again = bundle::clearOfPlants(b, a.position);
  EXPECT_EQ(again.position, a.position) << again.note;
  EXPECT_TRUE(again.note.empty());

  const double agl = 0.7 * tree->heightM;
  const glm::dvec3 inCrown(tree->x, tree->y + 0.3, ground.groundM(tree->x, tree->y + 0.3) + agl);
  const bundle::Clearance t = bundle::clearOfPlants(b, inCrown);
  EXPECT_GT(t.movedM, 0.5 * tree->radiusM) << t.note;
  EXPECT_GT(std::hypot(t.position.x - tree->x, t.position.y - tree->y), tree->radiusM);
  EXPECT_NEAR(t.position.z - ground.groundM(t.position.x, t.position.y), agl + t.liftedM, 1e-6);
  EXPECT_NE(t.note.find(b.species.at(std::size_t(tree->species)).def.name), std::string::npos)
      << t.note;
  EXPECT_TRUE(bundle::clearOfPlants(b, t.position).note.empty());

  // A camera asked for inside the bush: render lifts it and says so.
  const geo::LonLat at = b.frame.toLonLat(bush->x + 0.1, bush->y);
  char lat[32], lon[32];
  std::snprintf(lat, sizeof lat, "%.8f", at.lat);
  std::snprintf(lon, sizeof lon, "%.8f", at.lon);
  const auto r = test::runMacchia({"render", test::sampleBundle().string(), "--lat", lat, "--lon",
                                   lon, "--agl", "0.8", "--size", "32x18", "-o",
                                   (test::freshDir("clearance") / "c.png").string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("camera: kept out of a"), std::string::npos) << r.err;
}

// An eye inside a building steps out to the nearest side of its footprint
// (a street or a yard), at the same height over the ground.
TEST(CameraClearance, theEyeLeavesABuildingForTheStreet) {
  const bundle::SceneBundle b = bundle::openBundle(test::sampleBundle());
  ASSERT_GT(b.buildings.size(), 1000u);
  const town::Building& h = b.buildings[b.buildings.size() / 2];
  const double ground = b.surface().groundM(h.x, h.y);
  const bundle::Clearance c = bundle::clearOfPlants(b, {h.x, h.y, ground + 1.7});
  EXPECT_FALSE(h.near(c.position.x, c.position.y, 0.29)) << c.note;
  EXPECT_LE(c.movedM, 0.5 * std::max(h.widthM, h.depthM) + 1.0);
  EXPECT_GE(c.movedM, 0.5 * std::min(h.widthM, h.depthM));
  EXPECT_NE(c.note.find("camera: kept out of a"), std::string::npos) << c.note;
  // Above the roof it stays.
  const glm::dvec3 over(h.x, h.y, h.eavesM + h.ridgeM() + 5);
  EXPECT_EQ(bundle::clearOfPlants(b, over).position, over);
}
