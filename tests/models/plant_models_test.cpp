// The plant models (issue 20, item 2): branching skeletons after Weber & Penn
// with leaf cards, fitted to each species' size, three LODs, variants, and
// the procedural textures they sample.
#include "models/plant_models.hpp"
#include "models/plant_textures.hpp"
#include "models/species_params.hpp"
#include "models/weber_penn.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace macchia::models {
namespace {

scatter::SpeciesDef species(const char* name, scatter::SpeciesKind kind, double hMin, double hMax,
                            double cMin, double cMax) {
  scatter::SpeciesDef d;
  d.name = name;
  d.kind = kind;
  d.heightMinM = hMin, d.heightMaxM = hMax;
  d.radiusM = 0.5 * cMin;
  d.crownMinM = cMin, d.crownMaxM = cMax;
  return d;
}

const std::vector<scatter::SpeciesDef>& theSpecies() {
  using K = scatter::SpeciesKind;
  static const std::vector<scatter::SpeciesDef> all{
      species("Pinus halepensis", K::Tree, 10, 15, 2.5, 5),
      species("Quercus ilex", K::Tree, 6, 12, 3, 6),
      species("Olea europaea", K::Tree, 4, 8, 2, 4),
      species("Cupressus sempervirens", K::Tree, 10, 20, 0.6, 1.5),
      species("Arbutus unedo", K::Shrub, 2, 5, 1.5, 3),
      species("Pistacia lentiscus", K::Shrub, 1, 3, 1.5, 3),
      species("Myrtus communis", K::Shrub, 1, 3, 0.8, 1.8),
      species("Cistus creticus", K::Shrub, 0.3, 0.8, 0.4, 0.8)};
  return all;
}

double hullArea(const PlantMesh& m) {
  std::vector<cv::Point2f> xy, hull;
  for (const auto& p : m.positions)
    xy.emplace_back(p[0], p[1]);
  cv::convexHull(xy, hull);
  return cv::contourArea(hull);
}

double cardArea(const PlantMesh& m) {
  double a = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    if (m.materials[m.indices[k]] != Material::Leaves) continue;
    const auto& p = m.positions[m.indices[k]];
    const auto& q = m.positions[m.indices[k + 1]];
    const auto& r = m.positions[m.indices[k + 2]];
    const double u[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
    const double v[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
    a += 0.5 *
         std::sqrt(std::pow(u[1] * v[2] - u[2] * v[1], 2) + std::pow(u[2] * v[0] - u[0] * v[2], 2) +
                   std::pow(u[0] * v[1] - u[1] * v[0], 2));
  }
  return a;
}

TEST(ShapeRatio, followsThePapersTable) {
  EXPECT_DOUBLE_EQ(shapeRatio(CrownShape::Conical, 0.0), 0.2);
  EXPECT_DOUBLE_EQ(shapeRatio(CrownShape::Conical, 1.0), 1.0);
  EXPECT_NEAR(shapeRatio(CrownShape::Spherical, 0.5), 1.0, 1e-12);
  EXPECT_NEAR(shapeRatio(CrownShape::Spherical, 1.0), 0.2, 1e-12);
  EXPECT_NEAR(shapeRatio(CrownShape::Hemispherical, 1.0), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(shapeRatio(CrownShape::Cylindrical, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(shapeRatio(CrownShape::TaperedCylindrical, 0.0), 0.5);
  EXPECT_NEAR(shapeRatio(CrownShape::Flame, 0.7), 1.0, 1e-12);
  EXPECT_NEAR(shapeRatio(CrownShape::Flame, 1.0), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(shapeRatio(CrownShape::InverseConical, 1.0), 0.2);
  EXPECT_NEAR(shapeRatio(CrownShape::TendFlame, 0.7), 1.0, 1e-12);
}

// Every species: a valid mesh of bark and leaves at three LODs, each coarser
// one lighter, all of the species' size, with the crown's area kept.
TEST(PlantModels, everySpeciesIsBarkAndLeavesFittedToItsSizeAtThreeLods) {
  for (const auto& d : theSpecies()) {
    const Archetype a = archetypeOf("", d);
    ASSERT_NE(a, Archetype::Rock) << d.name;
    const PlantModel m = makePlantModel(d, a, modelSeed(d.name));
    ASSERT_EQ(m.lods.size(), 3u) << d.name;
    EXPECT_DOUBLE_EQ(m.heightM, 0.5 * (d.heightMinM + d.heightMaxM));
    EXPECT_DOUBLE_EQ(m.radiusM, d.crownMean());
    for (std::size_t l = 0; l < 3; ++l) {
      const PlantMesh& mesh = m.lods[l];
      const std::size_t n = mesh.positions.size();
      ASSERT_EQ(mesh.normals.size(), n);
      ASSERT_EQ(mesh.colours.size(), n);
      ASSERT_EQ(mesh.uvs.size(), n);
      ASSERT_EQ(mesh.materials.size(), n);
      ASSERT_EQ(mesh.indices.size() % 3, 0u);
      std::size_t bark = 0, leaves = 0;
      for (std::size_t k = 0; k < mesh.indices.size(); k += 3) {
        for (int j = 0; j < 3; ++j)
          ASSERT_LT(mesh.indices[k + std::size_t(j)], n) << d.name;
        const Material t = mesh.materials[mesh.indices[k]];
        EXPECT_EQ(mesh.materials[mesh.indices[k + 1]], t);
        EXPECT_EQ(mesh.materials[mesh.indices[k + 2]], t);
        (t == Material::Leaves ? leaves : bark) += 1;
      }
      EXPECT_GT(bark, 0u) << d.name << " LOD " << l;
      EXPECT_GT(leaves, 0u) << d.name << " LOD " << l;
      float top = 0;
      for (const auto& p : mesh.positions) {
        for (float c : p)
          ASSERT_TRUE(std::isfinite(c));
        top = std::max(top, p[2]);
      }
      if (l == 0) {
        EXPECT_NEAR(top, m.heightM, 1e-3 * m.heightM) << d.name;
        EXPECT_NEAR(hullArea(mesh), M_PI * m.radiusM * m.radiusM,
                    0.01 * M_PI * m.radiusM * m.radiusM)
            << d.name;
      } else {
        EXPECT_LT(mesh.triangles(), m.lods[l - 1].triangles()) << d.name << " LOD " << l;
        EXPECT_LE(top, 1.15 * m.heightM) << d.name;
        // Fewer, larger cards: about the finest level's leaf area.
        EXPECT_NEAR(cardArea(mesh) / cardArea(m.lods[0]), 1.0, 0.25) << d.name << " LOD " << l;
      }
      for (const auto& nrm : mesh.normals)
        EXPECT_NEAR(std::hypot(nrm[0], nrm[1], nrm[2]), 1.0, 1e-4);
    }
    EXPECT_GE(m.lods[0].triangles(), 500u) << d.name;
    EXPECT_LE(m.lods[0].triangles(), 4000u) << d.name; // a thicket draws hundreds near
    EXPECT_LE(m.lods[2].triangles(), 200u) << d.name;
  }
}

TEST(PlantModels, theSameSeedGrowsTheSamePlantAndEveryVariantAnother) {
  const auto& d = theSpecies()[1];
  const auto a = makePlantModel(d, Archetype::Oak, 42, 0);
  const auto b = makePlantModel(d, Archetype::Oak, 42, 0);
  ASSERT_EQ(a.lods[0].positions, b.lods[0].positions);
  EXPECT_EQ(a.lods[0].colours, b.lods[0].colours);
  for (int v = 1; v < kVariants; ++v) {
    const auto c = makePlantModel(d, Archetype::Oak, 42, v);
    EXPECT_NE(a.lods[0].positions, c.lods[0].positions) << v;
  }
  // The renderer and the exports pick a plant's variant from its rotation:
  // every variant is drawn.
  std::vector<int> seen(kVariants, 0);
  for (int r = 0; r < 256; ++r)
    ++seen[std::size_t(variantOf(r))];
  for (int n : seen)
    EXPECT_EQ(n, 256 / kVariants);
}

// The species' shapes, as the parameters describe them.
TEST(PlantModels, pinesStandOnBareTrunksAndShrubsLeafToTheGround) {
  auto lowestLeaf = [](const PlantModel& m) {
    float z = 1e9f;
    for (std::size_t i = 0; i < m.lods[0].positions.size(); ++i)
      if (m.lods[0].materials[i] == Material::Leaves) z = std::min(z, m.lods[0].positions[i][2]);
    return z / float(m.heightM);
  };
  const auto& all = theSpecies();
  EXPECT_GT(lowestLeaf(makePlantModel(all[0], Archetype::Pine, 3)), 0.35);   // Aleppo pine
  EXPECT_LT(lowestLeaf(makePlantModel(all[3], Archetype::Cypress, 3)), 0.2); // cypress column
  EXPECT_LT(lowestLeaf(makePlantModel(all[5], Archetype::Mastic, 3)), 0.25); // mastic mound
}

// The shape ratio drives the first branches' lengths: a conical crown is
// widest at its base, an inverse-conical one at its top.
TEST(WeberPenn, theCrownShapeSetsWhereBranchesAreLongest) {
  auto spread = [](CrownShape shape) {
    TreeParams p = speciesLook(Archetype::Oak).tree;
    p.shape = shape;
    p.level[0].segSplits = 0;
    p.level[0].curveV = 0;
    p.baseSize = 0.1;
    const PlantMesh m = growWeberPenn(p, 9, 2, {255, 255, 255});
    double low = 0, high = 0;
    int nl = 0, nh = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
      if (m.materials[i] != Material::Leaves) continue;
      const auto& q = m.positions[i];
      const double r = std::hypot(q[0], q[1]);
      if (q[2] < 0.45)
        low += r, ++nl;
      else if (q[2] > 0.75)
        high += r, ++nh;
    }
    return std::pair{nl ? low / nl : 0.0, nh ? high / nh : 0.0};
  };
  const auto cone = spread(CrownShape::Conical);
  const auto inverse = spread(CrownShape::InverseConical);
  EXPECT_GT(cone.first, 1.3 * cone.second);
  EXPECT_GT(inverse.second, 1.3 * inverse.first);
}

TEST(PlantTextures, leavesAreCutOutAndBarkTilesSeamlessly) {
  for (Archetype a :
       {Archetype::Pine, Archetype::Oak, Archetype::Olive, Archetype::Cypress, Archetype::Arbutus,
        Archetype::Mastic, Archetype::Myrtle, Archetype::Garrigue}) {
    const PlantTextures t = makePlantTextures(a, 5);
    ASSERT_EQ(t.leaves.width, kPlantTextureSize);
    ASSERT_EQ(t.leaves.channels, 4);
    std::size_t opaque = 0;
    for (std::size_t i = 3; i < t.leaves.pixels.size(); i += 4)
      opaque += t.leaves.pixels[i] > 127;
    const double cover = double(opaque) / (kPlantTextureSize * kPlantTextureSize);
    EXPECT_GT(cover, 0.08) << archetypeName(a);
    EXPECT_LT(cover, 0.8) << archetypeName(a);
    // Bark: opaque, and its wrap-around seam no harsher than its texture.
    const io::Image8& b = t.bark;
    // The seam's step between columns no harsher than the texture's own
    // (its 95th percentile over the neighbouring column pairs).
    auto step = [&](int x0, int x1) {
      double d = 0;
      for (int y = 0; y < b.height; ++y)
        for (int c = 0; c < 3; ++c)
          d += std::abs(b.at(x1, y)[c] - b.at(x0, y)[c]);
      return d;
    };
    std::vector<double> steps;
    for (int x = 1; x < b.width; ++x)
      steps.push_back(step(x - 1, x));
    std::sort(steps.begin(), steps.end());
    const double seam = step(b.width - 1, 0), p95 = steps[steps.size() * 95 / 100];
    for (int y = 0; y < b.height; ++y)
      EXPECT_EQ(b.at(y % b.width, y)[3], 255);
    EXPECT_LE(seam, p95) << archetypeName(a);
  }
  EXPECT_TRUE(makePlantTextures(Archetype::Rock, 5).bark.pixels.empty());
}

} // namespace
} // namespace macchia::models
