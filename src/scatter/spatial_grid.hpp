#pragma once
#include "geo/grid.hpp"
#include "scatter/plants.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace macchia::scatter {

// A uniform grid of cells (4 x the largest radius) over the extent, each a
// linked list of plant indices: a collision query visits 2 x 2 cells, O(1).
// The lists' nodes hold the discs themselves: a query walks one array, not
// the plants and a link array in turn (two cache misses a hop instead of one).
class SpatialGrid {
public:
  SpatialGrid(const geo::GridSpec& extent, double maxRadiusM, std::size_t capacity);
  void clear();
  // Registers plants[i] (its index must be < capacity).
  void insert(const std::vector<Plant>& plants, std::int32_t i);
  // Whether a disc at (x, y) of radius r overlaps any registered plant.
  bool collides(double x, double y, double r) const;
  double cellM() const { return cell_; }

private:
  int cellOf(double x, double y, int& cx, int& cy) const;
  // Cells are stored in 32 x 32 blocks, so the cells of one region share a few
  // memory pages instead of one page per row.
  std::size_t slot(int cx, int cy) const {
    return (std::size_t(cy >> 5) * std::size_t(bx_) + std::size_t(cx >> 5)) * 1024u +
           std::size_t((cy & 31) << 5 | (cx & 31));
  }
  double x0_, y1_, cell_;
  int nx_, ny_, bx_;
  struct Node {
    float x, y, r;
    std::int32_t next;
  };
  std::vector<std::int32_t> head_;
  std::unique_ptr<Node[]> nodes_;
};

} // namespace macchia::scatter
