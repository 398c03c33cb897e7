// Every limit a build can hit is checked from an estimate before its first
// stage (issue 36): the estimate against what the sample's build holds, and
// scenes over max_plants or the machine's memory refused up front.
#include "geo/error.hpp"
#include "pipeline/build_estimate.hpp"
#include "pipeline/test_island.hpp"
#include "scene/scene.hpp"
#include "stages/georeference.hpp"
#include "support/test_support.hpp"

#include <chrono>
#include <gtest/gtest.h>

using namespace macchia;
namespace fs = std::filesystem;

// The coarse run's plants and grass against the sample's own build (its
// report.json, the test fixture's bundle).
TEST(BuildEstimate, theSamplesPlantsAndGrassWithinAFewPerCent) {
  const Scene scene = loadScene(test::writeSampleScene(test::freshDir("estimate_sample"), false));
  const Georeferencer g(scene.georeference);
  const auto t0 = std::chrono::steady_clock::now();
  const BuildEstimate e = estimateBuild(scene, g.plan());
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto j = nlohmann::json::parse(test::readFile(test::sampleBundle() / "report.json"));
  double expected = 0, grass = 0;
  for (const auto& [name, d] : j["scatter"]["density"].items())
    expected += d["expected"].get<double>();
  grass = j["scatter"]["grid"]["instances"].get<double>();
  std::printf("estimate: %zu high-cover plants (the build's targets %.0f), %zu grass (%.0f), "
              "%.1f km² land, %.2f GB, %.1f s; took %.2f s\n",
              e.highCoverPlants, expected, e.grassInstances, grass, e.landKm2, e.memoryBytes / 1e9,
              e.seconds, took);
  EXPECT_TRUE(e.coarse);
  EXPECT_NEAR(double(e.highCoverPlants), expected, 0.1 * expected);
  EXPECT_NEAR(double(e.grassInstances), grass, 0.15 * grass);
  EXPECT_NEAR(e.landKm2, j["coast"]["land_area_km2"].get<double>(), 3.0);
  EXPECT_EQ(e.demCells,
            std::size_t(j["frame"]["width"].get<int>() * j["frame"]["height"].get<int>()));
}

// A scene whose species ask for more than scatter.max_plants is refused
// before any stage runs (nothing in the stage cache, no bundle), naming the
// key, the estimate and the limit.
TEST(BuildEstimate, aSceneOverMaxPlantsIsRefusedBeforeAnyStageRuns) {
  const fs::path dir = test::freshDir("estimate_max_plants");
  const fs::path scene = test::writeSampleScene(dir, false);
  test::writeFile(scene, test::readFile(scene) + "\n[scatter]\nmax_plants = 100000\n");
  const auto r = test::runMacchia({"build", scene.string(), "-o", (dir / "out").string(),
                                   "--cache-dir", (dir / "cache").string()});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("scatter.max_plants: the species ask for about 9"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("over the limit of 100,000"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Pistacia lentiscus"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_TRUE(test::dirIsEmptyOrMissing(dir / "cache"));
}

// A density of a million a hectare with max_plants raised to allow it: the
// memory it would take is refused up front, naming the species' key (it was
// std::bad_alloc after 9 s, issue 39).
TEST(BuildEstimate, aDensityThatWouldNotFitInMemoryIsExit2NamingTheKey) {
  const fs::path dir = test::freshDir("estimate_memory");
  std::string species = test::presetList("[[species]]");
  const std::string from = "density_per_ha = 620";
  const auto at = species.find(from);
  ASSERT_NE(at, std::string::npos);
  species.replace(at, from.size(), "density_per_ha = 1e6");
  const fs::path scene = test::writeSampleScene(dir, false);
  test::writeFile(scene,
                  test::readFile(scene) + "\n[scatter]\nmax_plants = 1000000000000\n\n" + species);
  const auto t0 = std::chrono::steady_clock::now();
  const auto r =
      test::runMacchia({"build", scene.string(), "-o", (dir / "out").string(), "--no-cache"});
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("species[7].density_per_ha (Pistacia lentiscus"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("GiB of memory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::printf("refused in %.1f s: %s\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              r.err.c_str());
}
