#pragma once
// The eye kept out of crowns and bushes: a camera 2 m above the ground in a
// thicket otherwise sees the inside of a shrub. A plant's crown is taken as
// drawn: a shrub or rock fills its disc from the ground to its top; a tree's
// crown its disc over the upper 60 % of its height: ellipsoids of revolution
// (the models are rounded); a tree's trunk does not stop the eye.
#include "bundle/bundle.hpp"

#include <glm/glm.hpp>
#include <string>

namespace macchia::bundle {

struct Clearance {
  glm::dvec3 position{0.0}; // the eye, clear
  double movedM = 0;        // across the ground
  double liftedM = 0;       // up, besides the ground's own change under a move
  std::string note;         // what was done, for the output; empty if nothing
};

// The eye pushed out of every plant that holds it, then out of any building
// (to the nearest side of its footprint), `marginM` clear: out of a
// bush by lifting it over the top when that is at most `maxLiftM` in all, else
// (and out of trees) sideways, away from the plant's axis, keeping its height
// above the ground. Reads the plants near the eye (the paged cover or the
// loaded list). A single camera (render, compare, walk frames) lifts 1.5 m at
// most; the viewer's walk mode rides over the thicket (kWalkOverBushesM).
inline constexpr double kWalkOverBushesM = 3.5;
Clearance clearOfPlants(const SceneBundle& scene, const glm::dvec3& eye, double marginM = 0.3,
                        double maxLiftM = 1.5);

} // namespace macchia::bundle
