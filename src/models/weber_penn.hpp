#pragma once
// Recursive branching plants after Weber & Penn, "Creation and Rendering of
// Realistic Trees" (SIGGRAPH 1995): a trunk (or several stems from the
// ground), branch levels whose lengths follow the crown's shape ratio, curving
// and splitting stems, and leaf cards on the last level. Our parameters are a
// subset of the paper's, named as there with the level index as a suffix.
#include "models/plant_models.hpp"

#include <array>
#include <cstdint>

namespace macchia::models {

// The paper's crown shapes (its table of ShapeRatio).
enum class CrownShape {
  Conical,
  Spherical,
  Hemispherical,
  Cylindrical,
  TaperedCylindrical,
  Flame,
  InverseConical,
  TendFlame
};
// The paper's ShapeRatio(shape, ratio), ratio in [0, 1] from the crown's top.
double shapeRatio(CrownShape shape, double ratio);

// One stem level: 0 the trunk, 1.. the branches.
struct StemLevel {
  double length = 1, lengthV = 0; // nLength, nLengthV: of the parent's length
  double taper = 1; // nTaper: 1 narrows the stem to 10 % of its base radius at its tip
  int curveRes = 3; // nCurveRes: segments
  double curve = 0, curveBack = 0, curveV = 0; // degrees over the stem
  int branches = 0;                            // nBranches: children (the last level: none)
  double downAngle = 45, downAngleV = 0;       // degrees from the parent's axis
  double rotate = 140, rotateV = 0;            // degrees round the parent between children
  double segSplits = 0, splitAngle = 0;        // clones per segment and their angle
};

struct TreeParams {
  CrownShape shape = CrownShape::Spherical;
  double baseSize = 0.3;                 // bare part of the trunk, of its length
  double ratio = 0.02, ratioPower = 1.3; // trunk radius / length; child radius falls off
  double flare = 0.3;                    // the trunk's base widening
  int stems = 1;                         // stems from the ground (shrubs: several)
  double stemSpreadDeg = 0;              // their lean from the vertical
  int levels = 3;                        // stem levels (trunk included), 2..4
  std::array<StemLevel, 4> level{};
  int leaves = 6;                           // leaf cards per last-level stem at full detail
  double leafScale = 0.2, leafScaleX = 1.0; // card size, of the trunk's length
  double attractionUp = 0;                  // last levels bend to the sky (> 0) or droop (< 0)
  int tubeSides = 6;                        // the trunk's sides at full detail
};

// Grows one plant: `detail` 2 (finest) .. 0 (coarsest mesh); the same seed
// gives the same skeleton at every detail (coarser levels drop the finest
// branches' tubes and draw fewer, larger leaf cards). Vertex materials: bark
// for tubes, leaves for cards. Units are the trunk's length; callers scale.
PlantMesh growWeberPenn(const TreeParams& p, std::uint64_t seed, int detail,
                        std::array<std::uint8_t, 3> leafTint);

} // namespace macchia::models
