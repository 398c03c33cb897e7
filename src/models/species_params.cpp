#include "models/species_params.hpp"

namespace macchia::models {

namespace {

StemLevel level(double length, double lengthV, int curveRes, double curve, double curveV,
                int branches, double down, double downV, double rotate = 140, double rotateV = 20) {
  StemLevel l;
  l.length = length, l.lengthV = lengthV, l.curveRes = curveRes, l.curve = curve, l.curveV = curveV,
  l.branches = branches, l.downAngle = down, l.downAngleV = downV, l.rotate = rotate,
  l.rotateV = rotateV;
  return l;
}

// Maquis shrubs: several stems from the ground, a dense rounded mound.
SpeciesLook shrub(int stems, double spread, double down1, double leafScale, TextureStyle tex) {
  SpeciesLook s;
  TreeParams& t = s.tree;
  t.shape = CrownShape::Spherical;
  t.baseSize = 0.05, t.ratio = 0.035, t.ratioPower = 1.4, t.flare = 0.2;
  t.stems = stems, t.stemSpreadDeg = spread, t.levels = 3, t.tubeSides = 5;
  t.level[0] = level(1, 0, 3, 10, 30, 0, 0, 0);
  t.level[1] = level(0.5, 0.1, 3, 0, 40, 7, down1, 15);
  t.level[2] = level(0.5, 0.1, 2, 0, 30, 4, 45, 15);
  t.leaves = 5, t.leafScale = leafScale, t.leafScaleX = 1.0, t.attractionUp = 0.4;
  s.texture = tex;
  return s;
}

} // namespace

SpeciesLook speciesLook(Archetype a) {
  SpeciesLook s;
  TreeParams& t = s.tree;
  TextureStyle& x = s.texture;
  switch (a) {
  case Archetype::Pine: // Aleppo pine: a long, leaning bare trunk; an umbrella of upturned limbs
    t.shape = CrownShape::Hemispherical;
    t.baseSize = 0.55, t.ratio = 0.025, t.ratioPower = 1.5, t.flare = 0.4;
    t.stemSpreadDeg = 4, t.levels = 3, t.tubeSides = 8;
    t.level[0] = level(1, 0, 6, 0, 25, 0, 0, 0);
    t.level[1] = level(0.5, 0.1, 4, -45, 20, 12, 65, 10);
    t.level[2] = level(0.45, 0.1, 3, -20, 30, 12, 45, 15);
    t.leaves = 7, t.leafScale = 0.12, t.leafScaleX = 1.0, t.attractionUp = 0.6;
    x.leaf = LeafStyle::Needles, x.leafLengthPx = 30, x.leafWidthPx = 1;
    x.leafColour = {58, 84, 44}, x.leafColour2 = {86, 104, 52};
    x.bark = BarkStyle::Plates, x.barkColour = {126, 98, 80};
    break;
  case Archetype::Oak: // holm oak: a short forking trunk, a dense rounded crown
    t.shape = CrownShape::Spherical;
    t.baseSize = 0.25, t.ratio = 0.03, t.ratioPower = 1.3, t.flare = 0.5;
    t.levels = 3, t.tubeSides = 7;
    t.level[0] = level(1, 0, 5, 0, 20, 0, 0, 0);
    t.level[0].segSplits = 0.4, t.level[0].splitAngle = 25;
    t.level[1] = level(0.55, 0.1, 4, 10, 40, 16, 50, 15);
    t.level[2] = level(0.5, 0.1, 3, 0, 40, 9, 40, 10);
    t.leaves = 7, t.leafScale = 0.11, t.leafScaleX = 1.0, t.attractionUp = 0.3;
    x.leaf = LeafStyle::Broad, x.leafLengthPx = 13, x.leafWidthPx = 7;
    x.leafColour = {46, 66, 38}, x.leafColour2 = {74, 92, 58};
    x.bark = BarkStyle::Fissured, x.barkColour = {78, 70, 62};
    break;
  case Archetype::Olive: // olive: a gnarled trunk forking low, an open grey-green crown
    t.shape = CrownShape::Hemispherical;
    t.baseSize = 0.3, t.ratio = 0.045, t.ratioPower = 1.3, t.flare = 0.8;
    t.levels = 3, t.tubeSides = 7;
    t.level[0] = level(1, 0, 5, 0, 70, 0, 0, 0);
    t.level[0].segSplits = 0.5, t.level[0].splitAngle = 35;
    t.level[1] = level(0.6, 0.1, 4, -10, 50, 10, 50, 20);
    t.level[2] = level(0.45, 0.1, 3, 0, 40, 9, 45, 15);
    t.leaves = 6, t.leafScale = 0.12, t.leafScaleX = 0.9, t.attractionUp = -0.2;
    x.leaf = LeafStyle::Narrow, x.leafLengthPx = 20, x.leafWidthPx = 4.5;
    x.leafColour = {104, 118, 86}, x.leafColour2 = {150, 158, 136};
    x.bark = BarkStyle::Fissured, x.barkColour = {124, 116, 102};
    break;
  case Archetype::Cypress: // Italian cypress: a column of short upswept branches
    t.shape = CrownShape::TendFlame;
    t.baseSize = 0.03, t.ratio = 0.02, t.ratioPower = 1.2, t.flare = 0.3;
    t.levels = 3, t.tubeSides = 6;
    t.level[0] = level(1, 0, 8, 0, 5, 0, 0, 0);
    t.level[1] = level(0.16, 0.03, 3, -10, 10, 40, 18, 6, 137.5, 10);
    t.level[2] = level(0.6, 0.1, 2, 0, 10, 5, 20, 8);
    t.leaves = 4, t.leafScale = 0.07, t.leafScaleX = 0.7, t.attractionUp = 1.0;
    x.leaf = LeafStyle::Scales, x.leafLengthPx = 22, x.leafWidthPx = 4;
    x.leafColour = {40, 62, 40}, x.leafColour2 = {58, 80, 50};
    x.bark = BarkStyle::Fibrous, x.barkColour = {108, 88, 72};
    break;
  case Archetype::Arbutus: { // strawberry tree: a few stems, broad glossy leaves, red fruit
    s = shrub(3, 15, 50, 0.15, {});
    t.shape = CrownShape::Spherical, t.baseSize = 0.2, t.ratio = 0.03;
    t.level[0] = level(1, 0, 4, 0, 30, 0, 0, 0);
    t.level[1] = level(0.55, 0.1, 3, 0, 40, 10, 50, 15);
    t.level[2] = level(0.45, 0.1, 2, 0, 30, 6, 40, 10);
    t.leaves = 6, t.leafScaleX = 0.8;
    x.leaf = LeafStyle::Broad, x.leafLengthPx = 18, x.leafWidthPx = 8;
    x.leafColour = {52, 80, 38}, x.leafColour2 = {84, 106, 50};
    x.bark = BarkStyle::Smooth, x.barkColour = {140, 76, 54};
    x.dots = {206, 62, 34, 255};
    break;
  }
  case Archetype::Shrub:
  case Archetype::Mastic: { // mastic: a wide dense mound of pinnate leaves
    TextureStyle tex;
    tex.leaf = LeafStyle::Pinnate, tex.leafLengthPx = 9, tex.leafWidthPx = 4.5;
    tex.leafColour = {56, 80, 40}, tex.leafColour2 = {80, 98, 50};
    tex.bark = BarkStyle::Fissured, tex.barkColour = {100, 92, 80};
    s = shrub(5, 35, 55, 0.2, tex);
    break;
  }
  case Archetype::Myrtle: { // myrtle: upright stems, small pointed glossy leaves
    TextureStyle tex;
    tex.leaf = LeafStyle::Small, tex.leafLengthPx = 11, tex.leafWidthPx = 5;
    tex.leafColour = {46, 72, 38}, tex.leafColour2 = {70, 92, 48};
    tex.bark = BarkStyle::Fissured, tex.barkColour = {122, 102, 86};
    tex.dots = {236, 234, 220, 160};
    s = shrub(4, 20, 35, 0.17, tex);
    t.attractionUp = 0.5;
    break;
  }
  case Archetype::Garrigue: { // a low cushion of small grey leaves, pink flowers (cistus)
    TextureStyle tex;
    tex.leaf = LeafStyle::Small, tex.leafLengthPx = 9, tex.leafWidthPx = 4;
    tex.leafColour = {96, 108, 80}, tex.leafColour2 = {124, 132, 104};
    tex.bark = BarkStyle::Fissured, tex.barkColour = {112, 98, 82};
    tex.dots = {222, 150, 188, 255};
    s = shrub(6, 55, 45, 0.25, tex);
    t.shape = CrownShape::Hemispherical, t.levels = 2;
    t.level[0] = level(1, 0, 3, 20, 30, 0, 0, 0);
    t.level[1] = level(0.55, 0.1, 2, 0, 30, 8, 45, 20);
    t.leaves = 6, t.attractionUp = 0.5;
    break;
  }
  case Archetype::Rock:
    break;
  }
  return s;
}

} // namespace macchia::models
