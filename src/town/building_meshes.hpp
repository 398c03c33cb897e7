#pragma once
// The unit meshes every building is an instance of, shared by the renderer
// and scene.glb: local metres before scaling, x along the building's width,
// y along its depth, z up; faces counter-clockwise from outside, flat normals.
#include <array>
#include <cstdint>
#include <vector>

namespace macchia::town {

struct UnitMesh {
  std::vector<std::array<float, 3>> positions, normals;
  std::vector<std::uint32_t> indices;
};

// The walls and the flat top: x, y from -0.5 to 0.5, z from 0 to 1.
UnitMesh unitBox();
// A hip roof over the unit footprint: eaves at z 0, the ridge at z 1 along x,
// from -0.25 to 0.25.
UnitMesh unitHipRoof();

} // namespace macchia::town
