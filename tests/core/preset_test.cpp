// Presets (issue 36): a scene states only what differs from its preset; lists
// replace the preset's whole, tables merge key by key; `macchia scene` prints
// the resolved scene with each key's origin, or as one complete file.
#include "geo/error.hpp"
#include "scene/scene.hpp"
#include "support/test_support.hpp"

#include <gtest/gtest.h>
#include <sstream>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

// The lines of a TOML file that are not comments or blank.
int keyLines(const fs::path& p) {
  std::istringstream in(test::readFile(p));
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    const auto first = line.find_first_not_of(" \t");
    n += first != std::string::npos && line[first] != '#';
  }
  return n;
}

// Every file of two bundles byte for byte (report.json without its seconds).
void expectSameBundles(const fs::path& a, const fs::path& b) {
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    ++files;
    if (rel == "report.json") {
      auto strip = [](nlohmann::json j) {
        j.erase("stages");
        std::function<void(nlohmann::json&)> drop = [&](nlohmann::json& x) {
          if (!x.is_object()) return;
          x.erase("seconds");
          for (auto& [k, v] : x.items())
            drop(v);
        };
        drop(j);
        return j;
      };
      EXPECT_EQ(strip(nlohmann::json::parse(test::readFile(e.path()))),
                strip(nlohmann::json::parse(test::readFile(b / rel))));
    } else {
      EXPECT_EQ(test::readFile(e.path()), test::readFile(b / rel)) << rel;
    }
  }
  EXPECT_GT(files, 20u);
}

} // namespace

// The sample scenes give their inputs and what differs; the preset the rest.
// Each builds the same bundle as the whole scene `macchia scene --toml` writes.
TEST(Preset, theShortSampleBuildsTheSameBundleAsItsWholeScene) {
  EXPECT_LE(keyLines(test::sampleScene()), 30);
  const fs::path dir = test::freshDir("preset_whole");
  const fs::path shortScene = test::writeSampleScene(dir / "short", true);
  const auto whole = test::runMacchia({"scene", shortScene.string(), "--toml"});
  ASSERT_EQ(whole.exitCode, 0) << whole.err;
  test::writeFile(dir / "whole" / "scene.toml", whole.out);
  EXPECT_NE(whole.out.find("preset = 'none'"), std::string::npos);
  EXPECT_NE(whole.out.find("[[species]]"), std::string::npos);
  for (const char* which : {"short", "whole"}) {
    const auto r = test::runMacchia({"build", (dir / which / "scene.toml").string(), "-o",
                                     (dir / which / "out").string(), "--no-cache", "-q"});
    ASSERT_EQ(r.exitCode, 0) << which << ": " << r.err;
  }
  expectSameBundles(dir / "short" / "out", dir / "whole" / "out");
}

// A list the scene gives replaces the preset's whole; a table's keys override
// one by one; preset = "none" takes nothing.
TEST(Preset, aListReplacesThePresetsWholeAndATablesKeysOverrideOneByOne) {
  const fs::path dir = test::freshDir("preset_rules");
  const std::string dem =
      "[dem]\npath = \"" + (test::sampleDir() / "dem_srtm3_wgs84.tif").string() + "\"\n";
  test::writeFile(dir / "s.toml", dem + "[sea]\ncoast_height_m = 7\n"
                                        "[[species]]\nname = \"Only one\"\nkind = \"shrub\"\n"
                                        "radius_m = 1\ndensity_per_ha = 10\n");
  const Scene s = loadScene(dir / "s.toml");
  EXPECT_EQ(s.preset, "mediterranean");
  ASSERT_EQ(s.scatter.species.size(), 1u);
  EXPECT_EQ(s.scatter.species[0].def.name, "Only one");
  EXPECT_DOUBLE_EQ(s.sea.coastHeightM, 7.0);
  EXPECT_DOUBLE_EQ(s.sea.coastBlendM, 2.0);
  EXPECT_EQ(s.texturing.textures.size(), 9u); // the preset's
  EXPECT_EQ(s.classify.classes.classes.size(), 14u);
  EXPECT_EQ(s.scatter.crops.size(), 0u); // the preset's rows name species this scene lacks
  test::writeFile(dir / "n.toml", "[scene]\npreset = \"none\"\n" + dem);
  const Scene n = loadScene(dir / "n.toml");
  EXPECT_TRUE(n.scatter.species.empty());
  EXPECT_TRUE(n.texturing.textures.empty());
  EXPECT_TRUE(n.classify.classes.classes.empty());
  // A scene of its own classes: the preset's textures and species that name
  // preset classes take those classes' covers.
  test::writeFile(dir / "c.toml",
                  dem + "[[classes]]\nname = \"scrub\"\ncover = \"shrub\"\nhue = [60, 120]\n"
                        "[[classes]]\nname = \"other\"\ncover = \"bare\"\n");
  const Scene c = loadScene(dir / "c.toml");
  EXPECT_EQ(c.texturing.textures.size(), 9u);
  EXPECT_TRUE(c.scatter.crops.empty()); // nor its crops classes
  // An unknown preset is named with the ones there are.
  test::writeFile(dir / "u.toml", "[scene]\npreset = \"alpine\"\n" + dem);
  try {
    loadScene(dir / "u.toml");
    ADD_FAILURE() << "accepted preset alpine";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("u.toml:2 scene.preset"), std::string::npos) << m;
    EXPECT_NE(m.find("\"mediterranean\""), std::string::npos) << m;
  }
  // A bad value the preset would hold, given by the file, is the file's error.
  test::writeFile(dir / "b.toml", dem + "[scatter]\ngrass_density = 700\n");
  try {
    loadScene(dir / "b.toml");
    ADD_FAILURE() << "accepted grass_density 700";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.toml:4 scatter.grass_density"), std::string::npos)
        << e.what();
  }
}

// `macchia scene` lists every key with where it is set: the file's line or the preset's.
TEST(Preset, sceneCommandNamesEachKeysOrigin) {
  const auto r = test::runMacchia({"scene", test::sampleScene().string()});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  auto lineOf = [&](const std::string& key) {
    const auto at = r.out.find("\n" + key + " = ");
    EXPECT_NE(at, std::string::npos) << key;
    return at == std::string::npos ? std::string()
                                   : r.out.substr(at + 1, r.out.find('\n', at + 1) - at - 1);
  };
  EXPECT_NE(lineOf("frame.cell_m").find("# scene.toml:"), std::string::npos);
  EXPECT_NE(lineOf("sea.reference_shoreline").find("# scene.toml:"), std::string::npos);
  EXPECT_NE(lineOf("sea.coast_height_m").find("# preset mediterranean:"), std::string::npos);
  EXPECT_NE(lineOf("species[6].name").find("'Arbutus unedo'"), std::string::npos);
  EXPECT_NE(lineOf("classify.haze.percentile").find("0.1 "), std::string::npos);
  // A preset = "none" scene's keys are all its own.
  const fs::path dir = test::freshDir("preset_scene_cmd");
  test::writeFile(dir / "n.toml", "[scene]\npreset = \"none\"\n[dem]\npath = \"" +
                                      (test::sampleDir() / "dem_srtm3_wgs84.tif").string() +
                                      "\"\n");
  const auto n = test::runMacchia({"scene", (dir / "n.toml").string()});
  ASSERT_EQ(n.exitCode, 0) << n.err;
  EXPECT_EQ(n.out.find("preset mediterranean"), std::string::npos) << n.out;
  EXPECT_NE(n.out.find("dem.path = "), std::string::npos) << n.out;
  // A broken scene is the build's error.
  test::writeFile(dir / "bad.toml", "[dem]\npath = \"x.tif\"\n[frame]\ncell_m = -1\n");
  const auto bad = test::runMacchia({"scene", (dir / "bad.toml").string()});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("bad.toml:4 frame.cell_m"), std::string::npos) << bad.err;
}
