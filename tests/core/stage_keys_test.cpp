// The stage cache keys hash every field of a stage's options: changing any one
// of them (any field scene/scene_fields.hpp lists, in a scene where every
// optional part is present) changes that stage's key.
#include "geo/raster_source.hpp"
#include "pipeline/stage_keys.hpp"
#include "scene/scene_fields.hpp"
#include "support/test_support.hpp"

#include <gdal_utils.h>
#include <gtest/gtest.h>
#include <limits>
#include <optional>
#include <type_traits>

using namespace macchia;
namespace fs = std::filesystem;

namespace {

template <class T> struct IsOptional : std::false_type {};
template <class T> struct IsOptional<std::optional<T>> : std::true_type {};
template <class T> struct IsVector : std::false_type {};
template <class T> struct IsVector<std::vector<T>> : std::true_type {};

template <class T> void change(T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    v = !v;
  } else if constexpr (std::is_enum_v<T>) {
    v = T(std::underlying_type_t<T>(v) + 1);
  } else if constexpr (std::is_floating_point_v<T>) {
    v = v * 1.5 + 1.25;
  } else if constexpr (std::is_integral_v<T>) {
    v = T(v + 1);
  } else if constexpr (std::is_same_v<T, std::string>) {
    v += "~";
  } else if constexpr (IsOptional<T>::value) {
    if (v)
      change(*v);
    else
      v.emplace();
  } else if constexpr (IsVector<T>::value) {
    if (v.empty())
      v.emplace_back();
    else
      change(v.front());
  } else {
    change(v[0]); // std::array
  }
}

// Changes the field (or optional part, or list) numbered `target` in walk order.
class Perturb : public scene::FieldWalker<Perturb> {
public:
  Perturb(std::size_t target, fs::path otherFile)
      : target_(target)
      , other_(std::move(otherFile)) {}
  template <class T> void onLeaf(T& value, const scene::Offer&, bool) {
    if (hit()) change(value);
  }
  void onFile(fs::path& p) {
    if (hit()) p = other_;
  }
  template <class T> void onOptional(std::optional<T>& x) {
    if (!hit()) return;
    if (x)
      x.reset();
    else
      x.emplace();
  }
  template <class T> void onList(std::vector<T>& xs) {
    if (!hit()) return;
    if (xs.empty())
      xs.emplace_back();
    else
      xs.pop_back();
  }
  std::size_t count = 0;
  std::string where;

private:
  bool hit() {
    if (count++ != target_) return false;
    where = dotted();
    return true;
  }
  std::size_t target_;
  fs::path other_;
};

template <class Options, class Key>
void expectEveryFieldChangesTheKey(const Options& options, Key key, const char* stage) {
  const std::uint64_t base = key(options);
  Options all = options;
  Perturb counter(std::numeric_limits<std::size_t>::max(), {});
  fields(counter, all);
  ASSERT_GT(counter.count, 4u) << stage;
  for (std::size_t k = 0; k < counter.count; ++k) {
    Options changed = options;
    Perturb p(k, test::sampleDir() / "walk_ridge.toml");
    fields(p, changed);
    EXPECT_NE(key(changed), base) << stage << ": changing " << p.where << " kept the key";
  }
}

// The sample with every optional part of every stage's options present.
Scene everyPartPresent() {
  Scene s = loadScene(test::sampleScene());
  auto& g = s.georeference;
  g.synthetic.emplace();
  g.frame.cellM = 30.0;
  g.frame.extent = geo::LonLatBox{34.9, 32.7, 35.1, 32.9};
  g.image->options.boundsLonLat = geo::LonLatBox{34.9, 32.7, 35.1, 32.9};
  g.image->options.crs = "EPSG:4326";
  g.image->valueRange = std::array<double, 2>{0.0, 255.0};
  g.dem->options.nodata = -32768.0;
  g.rasters.push_back({"moisture", *g.dem});
  s.texturing.cellM = 10.0;
  s.texturing.textures.front().procedural = false;
  s.texturing.textures.front().path = test::sampleScene();
  s.scatter.splatCellM = 10.0;
  for (auto& c : s.classify.classes.classes)
    if (!c.ownBox && !c.boxes.empty()) c.ownBox = true;
  s.classify.classes.classes.front().boxes.push_back({}); // one in [[ranges]] too
  s.classify.training = test::sampleScene();
  g.image->extraBandNames = {"nir"};
  g.image->extraBands = {1};
  return s;
}

} // namespace

TEST(StageKeys, changingAnyGeoreferenceFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.georeference, [](const GeoreferenceOptions& o) { return georeferenceKey(o); },
      "georeference");
}

TEST(StageKeys, changingAnyClassifyFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.classify, [](const ClassifyOptions& o) { return classifyKey(o, 1); }, "classify");
}

TEST(StageKeys, changingAnyDemFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.dem, [](const DemOptions& o) { return demKey(o, 1, 2); }, "dem");
}

TEST(StageKeys, changingAnyCoastFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.sea, [](const CoastOptions& o) { return coastKey(o, 1, 2); }, "coast");
}

TEST(StageKeys, changingAnyTextureFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.texturing, [](const TextureOptions& o) { return textureKey(o, 1, 2, 3); }, "texture");
}

TEST(StageKeys, changingAnyScatterFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.scatter, [](const ScatterOptions& o) { return scatterKey(o, 1, 2, 3); }, "scatter");
}

TEST(StageKeys, changingAnyMeshFieldChangesItsKey) {
  const Scene s = everyPartPresent();
  expectEveryFieldChangesTheKey(
      s.mesh, [](const MeshOptions& o) { return meshKey(o, 1, 2); }, "mesh");
}

TEST(StageKeys, aStageKeyFollowsItsUpstreamKeysAndNothingElse) {
  const Scene s = loadScene(test::sampleScene());
  EXPECT_NE(coastKey(s.sea, 1, 2), coastKey(s.sea, 1, 3));
  EXPECT_NE(demKey(s.dem, 1, 2), demKey(s.dem, 1, 3)); // holes read the image's classes
  EXPECT_NE(meshKey(s.mesh, 1, 2), meshKey(s.mesh, 4, 2));
  // Messages only: the scene file's name is not an input of any result.
  GeoreferenceOptions renamed = s.georeference;
  renamed.fileLabel = "other.toml";
  EXPECT_EQ(georeferenceKey(renamed), georeferenceKey(s.georeference));
  // The same scene read twice gives the same keys.
  const StageKeys a = stageKeys(s), b = stageKeys(loadScene(test::sampleScene()));
  EXPECT_EQ(a.georeference, b.georeference);
  EXPECT_EQ(a.scatter, b.scatter);
  EXPECT_EQ(a.mesh, b.mesh);
}

TEST(StageKeys, aValueTwoStagesReadIsCopiedIntoBoth) {
  const Scene s = loadScene(test::sampleScene());
  EXPECT_EQ(s.mesh.seaLevelM, s.sea.seaLevelM);
  EXPECT_EQ(s.classify.landAboveM, s.sea.coastHeightM);
  EXPECT_EQ(s.dem.seaLevelM, s.sea.seaLevelM);
  EXPECT_EQ(s.dem.coastHeightM, s.sea.coastHeightM);
  EXPECT_EQ(s.dem.waterShare, s.sea.waterShare);
  EXPECT_EQ(s.texturing.seed, s.seed);
  EXPECT_EQ(s.scatter.seed, s.seed);
  EXPECT_EQ(s.georeference.seed, s.seed);
  EXPECT_EQ(s.scatter.splatCellM, s.texturing.cellM);
  EXPECT_EQ(s.texturing.maxImagePixels, s.georeference.limits.maxImagePixels);
  EXPECT_DOUBLE_EQ(s.mesh.tileM, 8.0 * s.scatter.regionM);
}

// The key holds what GDAL reads, not only the files the scene names: a VRT's
// tiles and the side files beside a raster (.prj, world files).
TEST(StageKeys, aVrtsTilesAndARastersSideFilesArePartOfTheKey) {
  const fs::path dir = test::freshDir("keys_vrt");
  for (const char* t : {"N32E034.hgt", "N32E035.hgt"})
    fs::copy_file(test::sampleDir() / "srtm3_tiles" / t, dir / t);
  // A VRT mosaic written by GDAL itself (gdalbuildvrt's library call).
  geo::initGdal();
  const std::string t0 = (dir / "N32E034.hgt").string(), t1 = (dir / "N32E035.hgt").string();
  const char* names[] = {t0.c_str(), t1.c_str()};
  GDALClose(GDALBuildVRT((dir / "tiles.vrt").c_str(), 2, nullptr, names, nullptr, nullptr));
  test::writeFile(dir / "s.toml", "[dem]\npath = \"tiles.vrt\"\n");
  const std::uint64_t before = georeferenceKey(loadScene(dir / "s.toml").georeference);
  // Edit one tile (a byte in the middle); the VRT file itself is unchanged.
  std::string bytes = test::readFile(dir / "N32E035.hgt");
  bytes[bytes.size() / 2] ^= 0x01;
  test::writeFile(dir / "N32E035.hgt", bytes);
  EXPECT_NE(georeferenceKey(loadScene(dir / "s.toml").georeference), before);

  // A side file: an ASCII grid's .prj gives its CRS.
  const auto side = geo::rasterSideFiles((test::sampleDir() / "srtm3_tiles/N32E034.hgt").string());
  EXPECT_TRUE(side.empty());
  test::writeFile(dir / "plain.asc", "ncols 4\nnrows 4\nxllcorner 0\nyllcorner 0\ncellsize 30\n"
                                     "1 2 3 4\n1 2 3 4\n1 2 3 4\n1 2 3 4\n");
  test::writeFile(dir / "plain.prj", "EPSG:32636\n");
  ASSERT_EQ(geo::rasterSideFiles((dir / "plain.asc").string()).size(), 1u);
  test::writeFile(dir / "a.toml", "[dem]\npath = \"plain.asc\"\n");
  const std::uint64_t k1 = georeferenceKey(loadScene(dir / "a.toml").georeference);
  test::writeFile(dir / "plain.prj", "EPSG:32635\n");
  EXPECT_NE(georeferenceKey(loadScene(dir / "a.toml").georeference), k1);
}
