#pragma once
// Meshing a footprint (CGAL: the pipeline's side only, never the renderer's):
// walls from its bottom to its eaves round every ring, and its roof — a flat
// top (constrained Delaunay triangulation of the rings), a hipped roof (the
// polygon's straight skeleton, each face at its offset time's height), or a
// gabled roof (a ridge along the long axis of the smallest enclosing
// rectangle, the walls rising to it at the gable ends).
#include "town/footprints.hpp"

namespace macchia::town {

// Rings cleaned for meshing: points closer than 5 cm merged, collinear points
// dropped, rings under 0.5 m² dropped, the outer ring counter-clockwise and the
// holes clockwise. Empty when the outer ring does not survive.
std::vector<Ring2> cleanRings(const std::vector<Ring2>& rings);

// Fills f.vertices and f.indices from f.rings, f.roof and the heights. A
// hipped roof the straight skeleton cannot make (a self-touching polygon) is
// made flat: f.roof says what was drawn. Returns false when the footprint has
// no area to draw.
bool meshFootprint(Footprint& f);

} // namespace macchia::town
