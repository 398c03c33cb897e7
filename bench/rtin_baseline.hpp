#pragma once
// A right-triangulated irregular network (RTIN, the restricted-quadtree family
// the paper's Lindstrom–Koller mesher belongs to), as a measured baseline for
// the greedy Delaunay mesher: a 2^k + 1 grid, the per-vertex error hierarchy of
// Evans, Kirkpatrick and Townsend, and a true max-error check over every
// sample. Only the benchmark uses it.
#include "geo/grid.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace macchia::bench {

class Rtin {
public:
  // heights: a (2^k + 1)² grid.
  explicit Rtin(const geo::Grid<float>& heights);
  // The triangles (vertex grid indices, counter-clockwise in grid space)
  // whose midpoint errors are at most threshold.
  std::vector<std::array<std::uint32_t, 3>> mesh(float threshold) const;
  // The true max vertical error of a mesh over every grid sample.
  double maxError(const std::vector<std::array<std::uint32_t, 3>>& triangles) const;

private:
  void emit(int ax, int ay, int bx, int by, int cx, int cy, float threshold,
            std::vector<std::array<std::uint32_t, 3>>& out) const;
  const geo::Grid<float>& h_;
  int size_ = 0;
  std::vector<float> errors_;
};

} // namespace macchia::bench
